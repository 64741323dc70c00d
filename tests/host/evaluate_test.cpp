// The paper's qualitative evaluation (section 8) on its default experiment (studio, two actors,
// external view of B to external-apex view of A): both planners find a path, the smoothed
// curves keep clear of the scene and the actors, and the tau-space path follows the linear
// interpolation of the view angle more closely than the Euclidean (Oskam) path.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "evaluate.hpp"

using namespace host;

namespace {

namespace fs = std::filesystem;

EvaluateOptions defaults() {
  EvaluateOptions o;
  o.roadmap.scene = std::string(DC_SAMPLES_DIR) + "/scenes/studio.obj";
  const fs::path dir = fs::temp_directory_path() / "dronecine_test_evaluate";
  fs::create_directories(dir);
  o.roadmap.cache = (dir / "roadmap.dcrm").string();  // never the shared cache beside the scene
  o.roadmap.quiet = true;
  return o;
}

class Evaluate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ctx_ = new Context;
    result_ = new EvalResult(run_evaluation(*ctx_, defaults()));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete ctx_;
  }
  static Context* ctx_;
  static EvalResult* result_;
};
Context* Evaluate::ctx_ = nullptr;
EvalResult* Evaluate::result_ = nullptr;

TEST_F(Evaluate, BothPathsAreFound) {
  for (const EvalPath& p : result_->paths) {
    SCOPED_TRACE(p.name);
    EXPECT_EQ(p.plan_status, DC_PLAN_EXACT);
    ASSERT_EQ(p.samples.size(), 200u);
    EXPECT_GT(p.length, 0.0);
    // The curve runs from the start viewpoint to the goal viewpoint.
    const auto near = [](const dc_vec3& a, const dc_vec3& b) { return std::hypot(a.x - b.x, a.y - b.y, a.z - b.z); };
    EXPECT_LT(near(p.samples.front().position, result_->start.position), 1e-6);
    EXPECT_LT(near(p.samples.back().position, result_->goal.position), 1e-6);
  }
}

TEST_F(Evaluate, SamplesAreUniformInArcLength) {
  for (const EvalPath& p : result_->paths) {
    SCOPED_TRACE(p.name);
    const double step = p.length / (p.samples.size() - 1);
    for (size_t k = 1; k < p.samples.size(); ++k) {
      const dc_vec3 &a = p.samples[k - 1].position, &b = p.samples[k].position;
      const double chord = std::hypot(a.x - b.x, a.y - b.y, a.z - b.z);
      EXPECT_LE(chord, step * 1.001) << "sample " << k;
      EXPECT_GE(chord, step * 0.95) << "sample " << k;  // chords of a curved arc are a little shorter
    }
  }
}

TEST_F(Evaluate, SmoothedPathsAreCollisionFree) {
  // Checked again here with the scene (static mesh and the actors' obstacles), not trusted from
  // the samples' own clearance field.
  for (const EvalPath& p : result_->paths) {
    SCOPED_TRACE(p.name);
    for (size_t k = 0; k < p.samples.size(); ++k) {
      double d = 0;
      ASSERT_EQ(dc_scene_clearance(ctx_->get(), p.samples[k].position, &d, nullptr), DC_OK);
      EXPECT_GE(d, 0.3) << "sample " << k << " at s = " << p.samples[k].s;
    }
  }
}

TEST_F(Evaluate, DistancesVanishWhereTheyMustByConstruction) {
  for (const EvalPath& p : result_->paths) {
    SCOPED_TRACE(p.name);
    // At the goal every distance to the goal framing is 0; at the start the interpolation is
    // the start framing itself.
    const EvalSample &first = p.samples.front(), &last = p.samples.back();
    EXPECT_LT(last.to_goal.position, 1e-6);
    EXPECT_LT(last.to_goal.screen_size, 1e-6);
    EXPECT_LT(last.to_goal.view_angle, 1e-6);
    EXPECT_LT(first.to_linear.position, 1e-6);
    EXPECT_LT(first.to_linear.screen_size, 1e-6);
    EXPECT_LT(first.to_linear.view_angle, 1e-6);
    for (const EvalSample& e : p.samples) {
      for (double v : {e.to_goal.position, e.to_goal.screen_size, e.to_goal.view_angle, e.to_linear.position,
                       e.to_linear.screen_size, e.to_linear.view_angle}) {
        EXPECT_GE(v, 0.0);
        EXPECT_LE(v, 2.0);
      }
    }
  }
}

// The paper's result (section 8, the view-angle figure): the tau-space path interpolates the
// view angle almost linearly, the shortest Euclidean path does not.
TEST_F(Evaluate, TauSpaceViewAngleIsCloserToLinearThanEuclidean) {
  const EvalSummary &tau = result_->paths[0].summary, &euclid = result_->paths[1].summary;
  ASSERT_EQ(result_->paths[0].metric, DC_METRIC_TAU);
  ASSERT_EQ(result_->paths[1].metric, DC_METRIC_EUCLIDEAN);
  EXPECT_LT(tau.mean_linear[2], euclid.mean_linear[2]);
}

}  // namespace
