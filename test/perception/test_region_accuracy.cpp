// The stepping-stones oracle's comparison on hand-built regions (horizontal rectangles whose
// expected verdicts follow from the geometry alone).
#include <gtest/gtest.h>

#include <cmath>

#include "pmpc_perception/region_accuracy.h"

namespace {

using namespace pmpc::perception;

TrueFace face(double x0, double y0, double x1, double y1, double z) {
  TrueFace f;
  f.min = Eigen::Vector2d(x0, y0);
  f.max = Eigen::Vector2d(x1, y1);
  f.height = z;
  return f;
}

/// Horizontal region over the world rectangle, shrunk boundary `shrink` inside it.
PlanarRegion rectangleRegion(double x0, double y0, double x1, double y1, double z, double shrink) {
  PlanarRegion r;
  const Eigen::Vector3d centre(0.5 * (x0 + x1), 0.5 * (y0 + y1), z);
  r.normal = Eigen::Vector3d::UnitZ();
  r.offset = z;
  r.planeToWorld = planeFrame(centre, r.normal);
  auto ring = [&](double d) {
    Polygon2d p;
    for (const auto& c : {Eigen::Vector2d(x0 + d, y0 + d), Eigen::Vector2d(x1 - d, y0 + d),
                          Eigen::Vector2d(x1 - d, y1 - d), Eigen::Vector2d(x0 + d, y1 - d)}) {
      p.push_back(r.liftToPlane(c.x(), c.y()));
    }
    makeCounterClockwise(p);
    return p;
  };
  r.boundary.outer = ring(0.0);
  r.shrunkBoundary.outer = ring(shrink);
  r.marginApplied = shrink > 0.0;
  return r;
}

// Two 20 cm stones 10 cm apart at 0 and 3 cm height.
const std::vector<TrueFace> kFaces = {face(0.0, 0.0, 0.2, 0.2, 0.0),
                                      face(0.3, 0.0, 0.5, 0.2, 0.03)};

TEST(RegionAccuracy, SignedDistanceOfAFace) {
  const TrueFace f = kFaces[0];
  EXPECT_NEAR(f.signedDistance({0.1, 0.1}), -0.1, 1e-12);  // centre: 10 cm to every edge
  EXPECT_NEAR(f.signedDistance({0.05, 0.1}), -0.05, 1e-12);
  EXPECT_NEAR(f.signedDistance({0.25, 0.1}), 0.05, 1e-12);   // off an edge
  EXPECT_NEAR(f.signedDistance({0.23, 0.24}), 0.05, 1e-12);  // off a corner: 3-4-5
}

TEST(RegionAccuracy, EachStoneItsOwnRegionPasses) {
  TerrainModel model;
  model.regions = {rectangleRegion(0.005, 0.005, 0.195, 0.195, 0.0, 0.03),
                   rectangleRegion(0.305, 0.005, 0.495, 0.195, 0.03, 0.03)};
  const TerrainAccuracy acc = evaluateTerrainAccuracy(model, kFaces, {0, 1});
  ASSERT_EQ(acc.faces.size(), 2U);
  for (int f = 0; f < 2; ++f) {
    const FaceAccuracy& a = acc.faces[static_cast<std::size_t>(f)];
    EXPECT_TRUE(a.ok()) << a.failure << " " << a.detail;
    EXPECT_EQ(a.dominantRegion, f);
    EXPECT_NEAR(a.coverage, 0.19 * 0.19 / 0.04, 0.02);
    EXPECT_EQ(a.footholdRegion, f);
    EXPECT_LE(a.footholdOutside, 0.0);
  }
  ASSERT_EQ(acc.regions.size(), 2U);
  for (const RegionAccuracy& r : acc.regions) {
    EXPECT_FALSE(r.bridges);
    EXPECT_EQ(r.touchedFaces.size(), 1U);
    EXPECT_EQ(r.mainFace, r.region);
    EXPECT_NEAR(r.gapArea, 0.0, 1e-12);
    EXPECT_NEAR(r.maxVertexOutside, -0.035, 1e-9);  // 5 mm + 3 cm inside
  }
}

TEST(RegionAccuracy, OneRegionOverTwoStonesBridgesTheGap) {
  TerrainModel model;
  model.regions = {rectangleRegion(0.0, 0.0, 0.5, 0.2, 0.015, 0.03)};
  const TerrainAccuracy acc = evaluateTerrainAccuracy(model, kFaces, {0, 1});
  ASSERT_EQ(acc.regions.size(), 1U);
  EXPECT_TRUE(acc.regions[0].bridges);
  EXPECT_EQ(acc.regions[0].touchedFaces.size(), 2U);
  // Shrunk boundary x in [0.03, 0.47]; the gap [0.2, 0.3] minus 2 cm of tolerance on each side,
  // over y in [0.03, 0.17]: 6 cm x 14 cm.
  EXPECT_NEAR(acc.regions[0].gapArea, 0.06 * 0.14, 2e-4);
  for (const FaceAccuracy& a : acc.faces) {
    EXPECT_EQ(a.failure, "bridge");
    EXPECT_EQ(a.dominantRegion, 0);
  }
}

TEST(RegionAccuracy, MissingStoneAndAPolygonOverTheEdge) {
  TerrainModel model;
  // Stone 0: region and shrunk boundary 3 cm past its +x edge (over the gap). Stone 1: none.
  model.regions = {rectangleRegion(0.0, 0.0, 0.23, 0.2, 0.0, 0.0)};
  const TerrainAccuracy acc = evaluateTerrainAccuracy(model, kFaces, {0, 1});
  EXPECT_EQ(acc.faces[0].failure, "gap");
  EXPECT_NEAR(acc.regions[0].gapArea, 0.01 * 0.2, 2e-4);  // the strip beyond 2 cm
  EXPECT_NEAR(acc.regions[0].maxVertexOutside, 0.03, 1e-9);
  EXPECT_NEAR(acc.regions[0].outsideArea, 0.03 * 0.2, 2e-4);
  EXPECT_EQ(acc.faces[1].failure, "no_region");
}

TEST(RegionAccuracy, RegionAtTheWrongHeightDoesNotCover) {
  TerrainModel model;
  model.regions = {rectangleRegion(0.0, 0.0, 0.2, 0.2, 0.1, 0.03)};  // 10 cm above the stone
  const TerrainAccuracy acc = evaluateTerrainAccuracy(model, kFaces, {0});
  EXPECT_EQ(acc.faces[0].failure, "no_region");
}

TEST(RegionAccuracy, RejectsBadInput) {
  TerrainModel model;
  EXPECT_THROW(evaluateTerrainAccuracy(model, kFaces, {2}), std::invalid_argument);
  RegionAccuracyParams p;
  p.sampleSpacing = 0.0;
  EXPECT_THROW(evaluateTerrainAccuracy(model, kFaces, {0}, p), std::invalid_argument);
  EXPECT_THROW(evaluateTerrainAccuracy(model, {face(0, 0, 0, 1, 0)}, {0}), std::invalid_argument);
}

}  // namespace

namespace {

using namespace pmpc::perception;

TEST(RegionAccuracy, SeamTheMapCannotSeeIsOneSurfaceButAStepIsNot) {
  // Two stones 1 cm apart: 1 cm apart in height they are one surface, 3 cm apart they are not.
  for (const double dz : {0.01, 0.03}) {
    const std::vector<TrueFace> faces = {face(0.0, 0.0, 0.2, 0.2, 0.0),
                                         face(0.21, 0.0, 0.41, 0.2, dz)};
    TerrainModel model;
    model.regions = {rectangleRegion(0.0, 0.0, 0.41, 0.2, 0.5 * dz, 0.03)};
    const TerrainAccuracy acc = evaluateTerrainAccuracy(model, faces, {0, 1});
    ASSERT_EQ(acc.regions.size(), 1U);
    EXPECT_EQ(acc.regions[0].touchedFaces.size(), 2U);
    EXPECT_NEAR(acc.regions[0].gapArea, 0.0, 1e-12);  // the seam is never 2 cm from a face
    EXPECT_EQ(acc.regions[0].bridges, dz > 0.02) << dz;
  }
}

}  // namespace
