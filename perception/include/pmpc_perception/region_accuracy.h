#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "pmpc_perception/convex_region.h"
#include "pmpc_perception/terrain_model.h"

namespace pmpc::perception {

/// A ground-truth horizontal rectangular foothold face (stepping stone or platform top), given by
/// the scene, never by perception.
struct TrueFace {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();  ///< lower x, y corner [m]
  Eigen::Vector2d max = Eigen::Vector2d::Zero();  ///< upper x, y corner [m]
  double height = 0.0;                            ///< [m]

  /// Euclidean distance of (x, y) outside the face (> 0), or minus the distance to the nearest
  /// edge inside it (<= 0) [m].
  double signedDistance(const Eigen::Vector2d& xy) const;
  Eigen::Vector2d center() const { return 0.5 * (min + max); }
  double area() const { return (max - min).prod(); }
};

/// Tolerances of the comparison (terrain model vs true faces).
struct RegionAccuracyParams {
  double sampleSpacing = 0.005;  ///< area sampling grid [m]
  /// A region covers a sample of a face only if its plane lies this close to the face height [m].
  double heightTolerance = 0.05;
  /// A region (its boundary) reaching this far inside another face touches it; shrunk-boundary
  /// points this far outside every face lie over a gap [m].
  double edgeTolerance = 0.02;
  /// Vertices of the convex foothold polygon may lie this far outside the true face [m].
  double maxFootholdOutside = 0.01;
  /// Shrunk-boundary area allowed over a gap [m^2] (sampling slop).
  double maxGapArea = 1e-4;
  /// Two faces closer than edgeTolerance whose heights differ by at most this are one surface:
  /// the map cannot see the seam and a foot cannot fall into it, so one region may cover both [m].
  double mergeableStep = 0.02;
  double minCoverage = 0.5;  ///< fraction of a face covered by exactly one (its) region
  /// Regions whose plane lies this far below the lowest face are the floor under a void: not
  /// compared (they are the controller's business, not a merge).
  double floorClearance = 0.3;
};

/// One region as the comparison sees it.
struct RegionAccuracy {
  int region = -1;
  std::vector<int> touchedFaces;      ///< faces the boundary reaches deeper than edgeTolerance into
  bool touchesSeparateFaces = false;  ///< two of touchedFaces are not one surface (mergeableStep)
  int mainFace = -1;                  ///< face with the largest overlap (-1: none)
  double gapArea = 0.0;           ///< shrunk-boundary area beyond edgeTolerance of every face [m^2]
  double outsideArea = 0.0;       ///< shrunk-boundary area outside the main face [m^2]
  double maxVertexOutside = 0.0;  ///< shrunk-boundary vertex farthest outside the main face [m]
  bool bridges = false;           ///< touchesSeparateFaces, or gapArea > maxGapArea
};

/// One checked face (a stone) as the comparison sees it.
struct FaceAccuracy {
  int face = -1;
  double coverage = 0.0;              ///< fraction covered by exactly one region (boundaries)
  int dominantRegion = -1;            ///< region covering most of the face
  double dominantCoverage = 0.0;      ///< fraction the dominant region covers
  int regionsCovering = 0;            ///< regions covering at least 5 % of the face
  bool dominantBridges = false;       ///< its region touches another face or lies over a gap
  bool dominantTouchesOther = false;  ///< its region reaches into another face
  double dominantGapArea = 0.0;       ///< its region's shrunk-boundary area over a gap [m^2]
  /// computeConvexFootholdRegion from the face centre (at the face height): its region and its
  /// polygon's vertex farthest outside the face [m] (+inf without a polygon).
  int footholdRegion = -1;
  double footholdOutside = 0.0;
  /// Empty if the face is its own region with a polygon inside it, else the first failed check:
  /// no_region, coverage, bridge (its region reaches into another face), gap (its region's
  /// shrunk boundary lies over a gap), foothold_region (the polygon from its centre is grown on
  /// another region), foothold_outside (that polygon leaves the face).
  std::string failure;
  std::string detail;  ///< the figures behind `failure`
  bool ok() const { return failure.empty(); }
};

struct TerrainAccuracy {
  std::vector<FaceAccuracy> faces;      ///< in the order of `checked`
  std::vector<RegionAccuracy> regions;  ///< regions near the checked faces (not the floor)
};

/// Compares a terrain model with the true faces: every face index in `checked` must be covered
/// by exactly one region that touches no other face and does not extend over a gap, and the
/// convex foothold polygon grown from its centre must lie inside it. `faces` lists every true
/// foothold face of the scene (stones and platforms) so that merges with any of them count.
TerrainAccuracy evaluateTerrainAccuracy(const TerrainModel& model,
                                        const std::vector<TrueFace>& faces,
                                        const std::vector<int>& checked,
                                        const RegionAccuracyParams& params = {},
                                        const ConvexGrowthParams& growth = {});

}  // namespace pmpc::perception
