// Scene module: mesh import, Embree rays, FCL clearances, bounds, obstacles, bad input.
#include <gtest/gtest.h>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "box_mesh.hpp"
#include "common/error.hpp"
#include "scene/scene.hpp"

using namespace dronecine;
using namespace dronecine::scene;
using geometry::Vec3;

namespace {

Scene make_scene(const dctest::Soup& s, SceneSettings settings = {}) {
  return Scene(mesh_from_arrays(s.xyz.data(), s.vertex_count(), s.indices.data(), s.triangle_count(), settings.import),
               settings);
}

Status status_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_GT(std::string(e.what()).size(), 10u) << "an error needs a sentence";
    return e.status();
  }
  return Status::Ok;
}

std::string studio() { return std::string(DC_SAMPLES_DIR) + "/scenes/studio.obj"; }

}  // namespace

TEST(SceneRays, HitDistancesOnKnownBox) {
  const Scene sc = make_scene(dctest::floor_and_cube());
  // From the floor's edge towards the cube face at y = 4.5.
  auto h = sc.raycast(Vec3(5, 0.5, 0.5), Vec3(0, 1, 0), 100);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->kind, HitKind::Static);
  EXPECT_NEAR(h->t, 4.0, 1e-5);
  EXPECT_NEAR(h->normal.y(), -1.0, 1e-6) << "normal faces the ray origin";
  // Straight down onto the floor; direction length must not matter.
  auto f = sc.raycast(Vec3(1, 1, 2), Vec3(0, 0, -7), 100);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->t, 2.0, 1e-5);
  EXPECT_NEAR(f->point.z(), 0.0, 1e-5);
  // Upwards: nothing above.
  EXPECT_FALSE(sc.raycast(Vec3(1, 1, 2), Vec3(0, 0, 1), 100));
  // max_t shorter than the hit.
  EXPECT_FALSE(sc.raycast(Vec3(5, 0.5, 0.5), Vec3(0, 1, 0), 3.9));
}

TEST(SceneRays, BoundedRayStopsAtTheBounds) {
  SceneSettings st;
  st.ceiling_z = 3.0;
  const Scene sc = make_scene(dctest::floor_and_cube(), st);
  auto h = sc.raycast_bounded(Vec3(1, 1, 2), Vec3(0, 0, 1), 100);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->kind, HitKind::Bounds);
  EXPECT_NEAR(h->t, 1.0, 1e-9);
}

TEST(SceneRays, SegmentVisibility) {
  const Scene sc = make_scene(dctest::floor_and_cube());
  EXPECT_FALSE(sc.segment_visible(Vec3(5, 2, 0.5), Vec3(5, 8, 0.5)));
  EXPECT_TRUE(sc.segment_visible(Vec3(5, 2, 1.5), Vec3(5, 8, 1.5)));
  EXPECT_TRUE(sc.segment_visible(Vec3(1, 1, 0.5), Vec3(3, 3, 0.5)));
}

TEST(SceneClearance, MatchesAnalyticDistanceToBoxes) {
  const Scene sc = make_scene(dctest::floor_and_cube());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.2, 9.8), uz(0.05, 3.0);
  int checked = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec3 p(u(rng), u(rng), uz(rng));
    // Analytic distance to the cube and the floor top.
    const Vec3 q = (p - Vec3(5, 5, 0.5)).cwiseAbs() - Vec3::Constant(0.5);
    const double cube = q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    if (cube < 0) {
      EXPECT_EQ(sc.static_clearance(p), 0.0) << "inside the cube at " << p.transpose();
      continue;
    }
    const double expected = std::min(cube, p.z());
    Vec3 closest;
    const double d = sc.static_clearance(p, &closest);
    EXPECT_NEAR(d, expected, 1e-6) << p.transpose();
    EXPECT_NEAR((closest - p).norm(), d, 1e-5);
    ++checked;
  }
  EXPECT_GT(checked, 400);
}

TEST(SceneClearance, SphereCollisionAgreesWithClearance) {
  SceneSettings st;
  st.ceiling_z = 3.0;
  const Scene sc = make_scene(dctest::floor_and_cube(), st);
  EXPECT_TRUE(sc.sphere_collides(Vec3(5, 5, 0.5), 0.1)) << "inside the cube";
  EXPECT_TRUE(sc.sphere_collides(Vec3(5, 3.9, 0.8), 0.7)) << "touches the cube face";
  EXPECT_FALSE(sc.sphere_collides(Vec3(5, 3.9, 0.8), 0.5));
  EXPECT_TRUE(sc.sphere_collides(Vec3(5, 2, 2.8), 0.3)) << "crosses the ceiling";
  EXPECT_TRUE(sc.sphere_collides(Vec3(5, 2, 0.2), 0.3)) << "crosses the floor";
}

TEST(SceneBounds, FloorAndCeilingFromMeshOrSettings) {
  const Scene a = make_scene(dctest::floor_and_cube());
  EXPECT_DOUBLE_EQ(a.floor_z(), -0.1);
  EXPECT_DOUBLE_EQ(a.ceiling_z(), 1.0);
  SceneSettings st;
  st.floor_z = 0.0;
  st.ceiling_z = 4.0;
  st.bounds_margin = 2.0;
  const Scene b = make_scene(dctest::floor_and_cube(), st);
  EXPECT_DOUBLE_EQ(b.floor_z(), 0.0);
  EXPECT_DOUBLE_EQ(b.ceiling_z(), 4.0);
  EXPECT_DOUBLE_EQ(b.bounds().min.x(), -2.0);
  EXPECT_DOUBLE_EQ(b.bounds().max.y(), 12.0);
  EXPECT_NE(a.content_hash(), b.content_hash()) << "bounds are part of the cache key";
}

TEST(SceneImport, YUpConversionMatchesZUpFile) {
  // studio.gltf is the Y-up twin of studio.obj, written by samples/gen.
  const auto zup = load_mesh_file(studio(), {UpAxis::Z, 1.0});
  const auto yup = load_mesh_file(std::string(DC_SAMPLES_DIR) + "/scenes/studio.gltf", {UpAxis::Y, 1.0});
  ASSERT_EQ(zup.triangles.size(), yup.triangles.size());
  EXPECT_LT((zup.bounds().min - yup.bounds().min).norm(), 1e-4);
  EXPECT_LT((zup.bounds().max - yup.bounds().max).norm(), 1e-4);
  // Read without conversion the glTF stands on its side: its "height" is the scene's depth.
  const auto raw = load_mesh_file(std::string(DC_SAMPLES_DIR) + "/scenes/studio.gltf", {UpAxis::Z, 1.0});
  EXPECT_NEAR(raw.bounds().max.y(), 4.0, 1e-4);
}

// Right-hand-rule normal of triangle t.
Vec3 normal_of(const TriangleMesh& m, size_t t) {
  const auto& tri = m.triangles[t];
  return (m.vertices[tri[1]] - m.vertices[tri[0]]).cross(m.vertices[tri[2]] - m.vertices[tri[0]]);
}

TEST(SceneImport, UnityLeftHandedYUpIsTheMirrorNotGltf) {
  // One floor triangle written as Unity stores it (x right, y up, z forward): its numeric
  // right-hand normal points up (+y). Unity (1, 0, 2) is 1 m right and 2 m ahead: dronecine
  // (1, 2, 0). glTF's conversion would put it 2 m behind.
  const double xyz[] = {0, 0, 0, 0, 0, 1, 1, 0, 2};
  const int32_t idx[] = {0, 1, 2};
  const auto unity = mesh_from_arrays(xyz, 3, idx, 1, {UpAxis::YLeft, 1.0});
  EXPECT_LT((unity.vertices[2] - Vec3(1, 2, 0)).norm(), 1e-12);
  EXPECT_GT(normal_of(unity, 0).z(), 0.0) << "the mirror must not turn the floor's normal down";
  const auto gltf = mesh_from_arrays(xyz, 3, idx, 1, {UpAxis::Y, 1.0});
  EXPECT_LT((gltf.vertices[2] - Vec3(1, -2, 0)).norm(), 1e-12);
}

TEST(SceneImport, UnityCopyOfTheStudioLoadsAsTheStudio) {
  // The studio rewritten in Unity's frame ((x, y, z) -> (x, z, y), winding reversed, as a
  // Unity exporter would) loads back to the same vertices and the same outward normals.
  const auto zup = load_mesh_file(studio(), {UpAxis::Z, 1.0});
  std::vector<double> xyz;
  for (const auto& v : zup.vertices) xyz.insert(xyz.end(), {v.x(), v.z(), v.y()});
  std::vector<int32_t> idx;
  for (const auto& t : zup.triangles) idx.insert(idx.end(), {t[0], t[2], t[1]});
  const auto back = mesh_from_arrays(xyz.data(), static_cast<int32_t>(zup.vertices.size()), idx.data(),
                                     static_cast<int32_t>(zup.triangles.size()), {UpAxis::YLeft, 1.0});
  ASSERT_EQ(back.triangles.size(), zup.triangles.size());
  for (size_t t = 0; t < zup.triangles.size(); ++t)
    ASSERT_LT((normal_of(back, t) - normal_of(zup, t)).norm(), 1e-9) << "triangle " << t;
  EXPECT_LT((back.bounds().max - zup.bounds().max).norm(), 1e-12);
}

TEST(SceneImport, UnknownUpAxisIsRefused) {
  const double xyz[] = {0, 0, 0, 0, 0, 1, 1, 0, 2};
  const int32_t idx[] = {0, 1, 2};
  EXPECT_EQ(status_of([&] { mesh_from_arrays(xyz, 3, idx, 1, {static_cast<UpAxis>(3), 1.0}); }),
            Status::InvalidArgument);
}

TEST(SceneImport, ScaleAppliesToEveryVertex) {
  const auto cm = load_mesh_file(studio(), {UpAxis::Z, 0.01});
  const auto m = load_mesh_file(studio(), {UpAxis::Z, 1.0});
  EXPECT_NEAR(cm.bounds().max.z(), 0.01 * m.bounds().max.z(), 1e-9);
}

TEST(SceneImport, FbxThroughAssimpRoundTrip) {
  // Assimp writes the studio as (ASCII) FBX; loading it back gives the same triangles.
  // Assimp 5.2's binary FBX writer produces files its own reader rejects, hence fbxa.
  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile(studio(), aiProcess_Triangulate);
  ASSERT_TRUE(s);
  const auto path = std::filesystem::temp_directory_path() / "dronecine_studio_test.fbx";
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(s, "fbxa", path.string()), AI_SUCCESS) << exporter.GetErrorString();
  const auto fbx = load_mesh_file(path.string(), {UpAxis::Z, 1.0});
  const auto obj = load_mesh_file(studio(), {UpAxis::Z, 1.0});
  EXPECT_EQ(fbx.triangles.size(), obj.triangles.size());
  EXPECT_LT((fbx.bounds().max - obj.bounds().max).norm(), 1e-3);
  std::filesystem::remove(path);
}

TEST(SceneObstacles, UpdatesChangeEveryQuery) {
  SceneSettings st;
  st.ceiling_z = 3.0;
  Scene sc = make_scene(dctest::floor_and_cube(), st);
  const Vec3 p(2, 2, 1.5);
  const double before = sc.clearance(p);
  EXPECT_NEAR(before, 1.5, 1e-6);
  Shape ball;
  ball.centre = Vec3(2, 3, 1.5);
  ball.radius = 0.5;
  const auto id = sc.obstacles().add(ball);
  EXPECT_NEAR(sc.clearance(p), 0.5, 1e-9);
  EXPECT_FALSE(sc.segment_visible(Vec3(2, 2, 1.5), Vec3(2, 4, 1.5)));
  EXPECT_TRUE(sc.sphere_collides(Vec3(2, 2.3, 1.5), 0.3));
  auto h = sc.raycast(p, Vec3(0, 1, 0), 10);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->kind, HitKind::Obstacle);
  EXPECT_NEAR(h->t, 0.5, 1e-9);
  EXPECT_NEAR(h->normal.y(), -1.0, 1e-4);
  sc.obstacles().set_pose(id, Vec3(8, 8, 1.5), 0, Vec3::Zero());
  EXPECT_NEAR(sc.clearance(p), 1.5, 1e-6);
  EXPECT_TRUE(sc.segment_visible(Vec3(2, 2, 1.5), Vec3(2, 4, 1.5)));
  sc.obstacles().remove(id);
  EXPECT_EQ(sc.obstacles().count(), 0);
}

TEST(SceneObstacles, BoxAndCapsuleGeometry) {
  Shape box;
  box.kind = ShapeKind::Box;
  box.centre = Vec3(0, 0, 1);
  box.half_extents = Vec3(1, 0.5, 1);
  box.yaw = M_PI / 2;  // long side now along Y
  EXPECT_NEAR(box.signed_distance(Vec3(0, 2, 1)), 1.0, 1e-9);
  EXPECT_NEAR(box.signed_distance(Vec3(2, 0, 1)), 1.5, 1e-9);
  auto t = box.ray_entry(Vec3(5, 0, 1), Vec3(-1, 0, 0));
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 4.5, 1e-9);
  Shape cap;
  cap.kind = ShapeKind::Capsule;
  cap.centre = Vec3(0, 0, 1);
  cap.radius = 0.3;
  cap.half_height = 0.6;
  EXPECT_NEAR(cap.signed_distance(Vec3(1, 0, 1.2)), 0.7, 1e-9);
  EXPECT_NEAR(cap.signed_distance(Vec3(0, 0, 3)), 3 - 1.6 - 0.3, 1e-9);
  auto top = cap.ray_entry(Vec3(0, 0, 5), Vec3(0, 0, -1));
  ASSERT_TRUE(top);
  EXPECT_NEAR(*top, 5 - 1.9, 1e-9);
  auto side = cap.ray_entry(Vec3(3, 0, 1), Vec3(-1, 0, 0));
  ASSERT_TRUE(side);
  EXPECT_NEAR(*side, 2.7, 1e-9);
}

TEST(SceneObstacles, StaleAndUnknownIdsAreErrors) {
  ObstacleSet set;
  Shape s;
  const auto a = set.add(s);
  set.remove(a);
  const auto b = set.add(s);  // reuses the slot with a new generation
  EXPECT_EQ(a.index, b.index);
  EXPECT_NE(a.generation, b.generation);
  EXPECT_EQ(status_of([&] { set.set_pose(a, Vec3(1, 1, 1), 0, Vec3::Zero()); }), Status::UnknownId);
  EXPECT_EQ(status_of([&] { set.remove({0, 0}); }), Status::UnknownId);
  EXPECT_EQ(status_of([&] { set.remove({99, 1}); }), Status::UnknownId);
  EXPECT_EQ(set.count(), 1);
}

TEST(SceneBadInput, EveryCaseNamesTheProblem) {
  const MeshImport ok;
  EXPECT_EQ(status_of([&] { load_mesh_file("/no/such/scene.obj", ok); }), Status::Io);
  EXPECT_EQ(status_of([&] { load_mesh_file(DC_SAMPLES_DIR, ok); }), Status::Io) << "a directory";
  const auto garbage = std::filesystem::temp_directory_path() / "dronecine_garbage.gltf";
  std::ofstream(garbage) << "{ this is not json";
  EXPECT_EQ(status_of([&] { load_mesh_file(garbage.string(), ok); }), Status::Io);
  const auto empty = std::filesystem::temp_directory_path() / "dronecine_empty.obj";
  std::ofstream(empty) << "# nothing\n";
  EXPECT_NE(status_of([&] { load_mesh_file(empty.string(), ok); }), Status::Ok);
  std::filesystem::remove(garbage);
  std::filesystem::remove(empty);

  dctest::Soup s = dctest::floor_and_cube();
  EXPECT_EQ(status_of([&] { mesh_from_arrays(s.xyz.data(), s.vertex_count(), s.indices.data(), s.triangle_count(), {UpAxis::Z, 0.0}); }),
            Status::InvalidArgument) << "zero scale";
  auto nan = s;
  nan.xyz[4] = std::nan("");
  EXPECT_EQ(status_of([&] { mesh_from_arrays(nan.xyz.data(), nan.vertex_count(), nan.indices.data(), nan.triangle_count(), ok); }),
            Status::BadScene);
  auto bad_index = s;
  bad_index.indices[5] = 1000;
  EXPECT_EQ(status_of([&] { mesh_from_arrays(bad_index.xyz.data(), bad_index.vertex_count(), bad_index.indices.data(), bad_index.triangle_count(), ok); }),
            Status::BadScene);
  // All-degenerate: three collinear points.
  const double line[] = {0, 0, 0, 1, 0, 0, 2, 0, 0};
  const int32_t tri[] = {0, 1, 2};
  EXPECT_EQ(status_of([&] { mesh_from_arrays(line, 3, tri, 1, ok); }), Status::BadScene);
  EXPECT_EQ(status_of([&] { mesh_from_arrays(line, 3, tri, 0, ok); }), Status::BadScene) << "no triangles";
  // Some degenerate: dropped and counted.
  auto mixed = s;
  mixed.indices.insert(mixed.indices.end(), {0, 0, 1});
  const auto m = mesh_from_arrays(mixed.xyz.data(), mixed.vertex_count(), mixed.indices.data(), mixed.triangle_count(), ok);
  EXPECT_EQ(m.dropped_degenerate, 1);
  EXPECT_EQ(m.triangles.size(), s.indices.size() / 3);
  // Ceiling under the floor.
  SceneSettings st;
  st.floor_z = 2.0;
  st.ceiling_z = 1.0;
  EXPECT_EQ(status_of([&] { make_scene(s, st); }), Status::BadScene);
  Shape bad;
  bad.radius = -1;
  ObstacleSet set;
  EXPECT_EQ(status_of([&] { set.add(bad); }), Status::InvalidArgument);
}

TEST(SceneSamples, GeneratedScenesHaveThePapersSizes) {
  struct Expect { const char* name; double w, d, h; };
  for (auto e : {Expect{"bench_medium_12x18x4", 12, 18, 4}, Expect{"bench_low_18x18x4", 18, 18, 4},
                 Expect{"bench_high_18x18x4", 18, 18, 4}, Expect{"bench_high_30x30x5", 30, 30, 5}}) {
    const auto m = load_mesh_file(std::string(DC_SAMPLES_DIR) + "/scenes/" + e.name + ".obj", {});
    const auto b = m.bounds();
    EXPECT_NEAR(b.size().x(), e.w + 0.4, 1e-6) << e.name;  // 0.2 m walls on each side
    EXPECT_NEAR(b.size().y(), e.d + 0.4, 1e-6) << e.name;
    EXPECT_NEAR(b.max.z(), e.h, 1e-6) << e.name;
  }
}
