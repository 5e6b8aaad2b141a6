// Terrain model vs ground-truth faces, by area sampling: the oracle of the stepping-stones
// perception work (issue 9). Independent of how the regions were made: only their planes and
// polygons are read.
#include "pmpc_perception/region_accuracy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace pmpc::perception {

double TrueFace::signedDistance(const Eigen::Vector2d& xy) const {
  const Eigen::Vector2d below = min - xy;
  const Eigen::Vector2d above = xy - max;
  const Eigen::Vector2d outside = below.cwiseMax(above).cwiseMax(0.0);
  if (outside.x() > 0.0 || outside.y() > 0.0) {
    return outside.norm();
  }
  return below.cwiseMax(above).maxCoeff();  // both components <= 0: minus the nearest edge
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Box2 {
  Eigen::Vector2d min = Eigen::Vector2d::Constant(kInf);
  Eigen::Vector2d max = Eigen::Vector2d::Constant(-kInf);
  void add(const Eigen::Vector2d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool intersects(const Box2& other, double grow) const {
    return (min.array() - grow <= other.max.array()).all() &&
           (other.min.array() <= max.array() + grow).all();
  }
};

Box2 worldBox(const PlanarRegion& region, const Polygon2d& ring) {
  Box2 box;
  for (const Eigen::Vector2d& p : ring) {
    box.add(region.toWorld(p).head<2>());
  }
  return box;
}

Box2 faceBox(const TrueFace& face) {
  Box2 box;
  box.add(face.min);
  box.add(face.max);
  return box;
}

/// Calls fn(xy) for the centres of a `spacing` grid over the box.
template <typename Fn>
void forEachSample(const Box2& box, double spacing, Fn&& fn) {
  const Eigen::Vector2d size = box.max - box.min;
  const int nx = std::max(1, static_cast<int>(std::ceil(size.x() / spacing)));
  const int ny = std::max(1, static_cast<int>(std::ceil(size.y() / spacing)));
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      fn(Eigen::Vector2d(box.min.x() + (i + 0.5) * spacing, box.min.y() + (j + 0.5) * spacing));
    }
  }
}

bool insideRegion(const PlanarRegion& region, const PolygonWithHoles& boundary,
                  const Eigen::Vector2d& xy) {
  return isInside(boundary, region.liftToPlane(xy.x(), xy.y()));
}

std::string fixed(double value, int digits) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << value;
  return out.str();
}

/// Faces the map cannot and need not separate: a seam narrower than edgeTolerance, a step of
/// at most mergeableStep.
bool oneSurface(const TrueFace& a, const TrueFace& b, const RegionAccuracyParams& p) {
  const Eigen::Vector2d gap = (a.min - b.max).cwiseMax(b.min - a.max).cwiseMax(0.0);
  return gap.norm() <= p.edgeTolerance && std::abs(a.height - b.height) <= p.mergeableStep;
}

void validate(const std::vector<TrueFace>& faces, const std::vector<int>& checked,
              const RegionAccuracyParams& p) {
  if (!(p.sampleSpacing > 0.0) || !(p.heightTolerance >= 0.0) || !(p.edgeTolerance >= 0.0) ||
      !(p.maxFootholdOutside >= 0.0) || !(p.mergeableStep >= 0.0) || !(p.maxGapArea >= 0.0) ||
      !(p.minCoverage >= 0.0) || !(p.floorClearance >= 0.0)) {
    throw std::invalid_argument(
        "evaluateTerrainAccuracy: sample spacing must be > 0 and every tolerance >= 0");
  }
  for (const TrueFace& face : faces) {
    if (!face.min.allFinite() || !face.max.allFinite() || !std::isfinite(face.height) ||
        !(face.max.array() > face.min.array()).all()) {
      throw std::invalid_argument("evaluateTerrainAccuracy: a face is empty or not finite");
    }
  }
  for (const int f : checked) {
    if (f < 0 || f >= static_cast<int>(faces.size())) {
      throw std::invalid_argument("evaluateTerrainAccuracy: checked face index " +
                                  std::to_string(f) + " out of range");
    }
  }
}

}  // namespace

TerrainAccuracy evaluateTerrainAccuracy(const TerrainModel& model,
                                        const std::vector<TrueFace>& faces,
                                        const std::vector<int>& checked,
                                        const RegionAccuracyParams& params,
                                        const ConvexGrowthParams& growth) {
  validate(faces, checked, params);
  TerrainAccuracy out;
  if (checked.empty()) {
    return out;
  }
  double lowestFace = kInf;
  for (const TrueFace& face : faces) {
    lowestFace = std::min(lowestFace, face.height);
  }
  Box2 checkedBox;
  for (const int f : checked) {
    checkedBox.add(faces[static_cast<std::size_t>(f)].min);
    checkedBox.add(faces[static_cast<std::size_t>(f)].max);
  }
  const double cell = params.sampleSpacing * params.sampleSpacing;

  // --- regions near the checked faces (above the floor) -----------------------------------------
  std::vector<int> nearRegions;
  std::vector<Box2> regionBoxes(model.regions.size());
  std::vector<int> regionSlot(model.regions.size(), -1);
  for (std::size_t r = 0; r < model.regions.size(); ++r) {
    const PlanarRegion& region = model.regions[r];
    if (region.boundary.empty() ||
        region.planeToWorld.translation().z() < lowestFace - params.floorClearance) {
      continue;
    }
    regionBoxes[r] = worldBox(region, region.boundary.outer);
    if (regionBoxes[r].intersects(checkedBox, 0.1)) {
      regionSlot[r] = static_cast<int>(nearRegions.size());
      nearRegions.push_back(static_cast<int>(r));
    }
  }
  for (const int r : nearRegions) {
    const PlanarRegion& region = model.regions[static_cast<std::size_t>(r)];
    RegionAccuracy acc;
    acc.region = r;
    std::vector<int> nearFaces;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      if (regionBoxes[static_cast<std::size_t>(r)].intersects(faceBox(faces[f]), 0.0)) {
        nearFaces.push_back(static_cast<int>(f));
      }
    }
    // Raw boundary: overlap per face (main face) and how deep it reaches into each.
    std::vector<long> overlap(nearFaces.size(), 0);
    std::vector<double> deepest(nearFaces.size(), kInf);
    forEachSample(regionBoxes[static_cast<std::size_t>(r)], params.sampleSpacing,
                  [&](const Eigen::Vector2d& xy) {
                    if (!insideRegion(region, region.boundary, xy)) {
                      return;
                    }
                    for (std::size_t k = 0; k < nearFaces.size(); ++k) {
                      const double d =
                          faces[static_cast<std::size_t>(nearFaces[k])].signedDistance(xy);
                      deepest[k] = std::min(deepest[k], d);
                      overlap[k] += d <= 0.0 ? 1 : 0;
                    }
                  });
    long bestOverlap = 0;
    for (std::size_t k = 0; k < nearFaces.size(); ++k) {
      if (deepest[k] < -params.edgeTolerance) {
        acc.touchedFaces.push_back(nearFaces[k]);
      }
      if (overlap[k] > bestOverlap) {
        bestOverlap = overlap[k];
        acc.mainFace = nearFaces[k];
      }
    }
    // Shrunk boundary (what footholds are chosen from): area over gaps and outside the main face.
    const PolygonWithHoles& shrunk =
        region.shrunkBoundary.empty() ? region.boundary : region.shrunkBoundary;
    forEachSample(worldBox(region, shrunk.outer), params.sampleSpacing,
                  [&](const Eigen::Vector2d& xy) {
                    if (!insideRegion(region, shrunk, xy)) {
                      return;
                    }
                    double nearest = kInf;
                    for (const TrueFace& face : faces) {
                      nearest = std::min(nearest, face.signedDistance(xy));
                    }
                    acc.gapArea += nearest > params.edgeTolerance ? cell : 0.0;
                    const bool onMain =
                        acc.mainFace >= 0 &&
                        faces[static_cast<std::size_t>(acc.mainFace)].signedDistance(xy) <= 0.0;
                    acc.outsideArea += onMain ? 0.0 : cell;
                  });
    acc.maxVertexOutside = acc.mainFace >= 0 ? -kInf : kInf;
    if (acc.mainFace >= 0) {
      for (const Eigen::Vector2d& p : shrunk.outer) {
        acc.maxVertexOutside = std::max(
            acc.maxVertexOutside, faces[static_cast<std::size_t>(acc.mainFace)].signedDistance(
                                      region.toWorld(p).head<2>()));
      }
    }
    for (std::size_t a = 0; a < acc.touchedFaces.size(); ++a) {
      for (std::size_t b = a + 1; b < acc.touchedFaces.size(); ++b) {
        acc.touchesSeparateFaces =
            acc.touchesSeparateFaces ||
            !oneSurface(faces[static_cast<std::size_t>(acc.touchedFaces[a])],
                        faces[static_cast<std::size_t>(acc.touchedFaces[b])], params);
      }
    }
    acc.bridges = acc.touchesSeparateFaces || acc.gapArea > params.maxGapArea;
    out.regions.push_back(std::move(acc));
  }

  // --- checked faces
  // -------------------------------------------------------------------------------
  for (const int f : checked) {
    const TrueFace& face = faces[static_cast<std::size_t>(f)];
    FaceAccuracy acc;
    acc.face = f;
    std::vector<int> candidates;
    for (const int r : nearRegions) {
      if (regionBoxes[static_cast<std::size_t>(r)].intersects(faceBox(face), 0.0)) {
        candidates.push_back(r);
      }
    }
    std::vector<long> covered(candidates.size(), 0);
    long samples = 0;
    long exactlyOne = 0;
    forEachSample(faceBox(face), params.sampleSpacing, [&](const Eigen::Vector2d& xy) {
      ++samples;
      int count = 0;
      for (std::size_t k = 0; k < candidates.size(); ++k) {
        const PlanarRegion& region = model.regions[static_cast<std::size_t>(candidates[k])];
        if (std::abs(region.heightAt(xy.x(), xy.y()) - face.height) <= params.heightTolerance &&
            insideRegion(region, region.boundary, xy)) {
          ++covered[k];
          ++count;
        }
      }
      exactlyOne += count == 1 ? 1 : 0;
    });
    acc.coverage = static_cast<double>(exactlyOne) / static_cast<double>(samples);
    long best = 0;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      acc.regionsCovering += covered[k] >= 0.05 * samples ? 1 : 0;
      if (covered[k] > best) {
        best = covered[k];
        acc.dominantRegion = candidates[k];
      }
    }
    acc.dominantCoverage = static_cast<double>(best) / static_cast<double>(samples);
    const RegionAccuracy* dominant = nullptr;
    if (acc.dominantRegion >= 0) {
      dominant = &out.regions[static_cast<std::size_t>(
          regionSlot[static_cast<std::size_t>(acc.dominantRegion)])];
      acc.dominantBridges = dominant->bridges;
      acc.dominantTouchesOther = dominant->touchesSeparateFaces;
      acc.dominantGapArea = dominant->gapArea;
    }
    const Eigen::Vector2d c = face.center();
    const auto foothold = computeConvexFootholdRegion(
        model.regions, Eigen::Vector3d(c.x(), c.y(), face.height), growth);
    acc.footholdOutside = kInf;
    if (foothold) {
      acc.footholdRegion = foothold->regionIndex;
      acc.footholdOutside = -kInf;
      for (const Eigen::Vector2d& p : foothold->polygon) {
        const Eigen::Vector3d w = foothold->planeToWorld * Eigen::Vector3d(p.x(), p.y(), 0.0);
        acc.footholdOutside = std::max(acc.footholdOutside, face.signedDistance(w.head<2>()));
      }
    }
    if (acc.dominantRegion < 0) {
      acc.failure = "no_region";
    } else if (acc.coverage < params.minCoverage || acc.dominantCoverage < params.minCoverage) {
      acc.failure = "coverage";
      acc.detail =
          "covered " + fixed(acc.coverage, 2) + ", by its region " + fixed(acc.dominantCoverage, 2);
    } else if (dominant->touchesSeparateFaces) {
      acc.failure = "bridge";
      acc.detail =
          "its region reaches into " + std::to_string(dominant->touchedFaces.size()) + " faces";
    } else if (dominant->gapArea > params.maxGapArea) {
      acc.failure = "gap";
      acc.detail = "its region lies " + fixed(1e4 * dominant->gapArea, 1) + " cm^2 over a gap";
    } else if (acc.footholdRegion != acc.dominantRegion) {
      acc.failure = "foothold_region";
      acc.detail = "polygon grown on region " + std::to_string(acc.footholdRegion);
    } else if (acc.footholdOutside > params.maxFootholdOutside) {
      acc.failure = "foothold_outside";
      acc.detail = "polygon " + fixed(100.0 * acc.footholdOutside, 1) + " cm outside";
    }
    out.faces.push_back(std::move(acc));
  }
  return out;
}

}  // namespace pmpc::perception
