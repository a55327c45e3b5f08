// The library as a C++ user meets it (include/ancf/): a model built with ModelBuilder is the
// model a scene file builds, the builder rejects bad items with the scene reader's very
// messages, and the solvers use the options they are handed, not any others.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ancf/ancf.h>

namespace ancf {
namespace {

// The elastica S1 cantilever at alpha = 3 (docs/reference-problems.md), as a scene file.
constexpr const char* kCantileverScene = R"({
  "beams": [{"name": "c", "start": [0, 0], "direction": [1, 0], "length": 1, "elements": 8,
             "EA": 1e7, "EI": 1, "formulation": "gerstmayr_irschik"}],
  "supports": [{"type": "clamp", "beam": "c", "node": "start"}],
  "loads": [{"type": "force", "beam": "c", "node": "end", "value": [0, -3]}],
  "analysis": {"type": "static", "load_steps": 4}
})";

BeamSpec Cantilever() {
  BeamSpec beam;
  beam.name = "c";
  beam.length = 1;
  beam.elements = 8;
  beam.section.EA = 1e7;
  beam.section.EI = 1;
  beam.section.formulation = "gerstmayr_irschik";
  return beam;
}

// The same cantilever from C++ and from JSON: the same solve, bit for bit.
TEST(LibraryApi, BuilderModelSolvesAsTheSceneFile) {
  ModelBuilder builder;
  const int b = builder.AddBeam(Cantilever());
  SupportSpec clamp;
  clamp.node = builder.Start(b);
  builder.AddSupport(clamp);
  LoadSpec tip;
  tip.node = builder.End(b);
  tip.value = Eigen::Vector2d(0, -3);
  builder.AddLoad(tip);
  const Model model = builder.Build();
  StaticOptions options;
  options.load_steps = 4;
  const StaticSummary from_code = SolveStatic(model, options);

  const Scene scene = ParseScene(kCantileverScene);
  const StaticSummary from_file = SolveStatic(scene.model, scene.analysis.statics);
  ASSERT_TRUE(from_code.usable()) << from_code.message;
  ASSERT_TRUE(from_file.usable()) << from_file.message;
  EXPECT_EQ(from_code.steps, from_file.steps);
  EXPECT_EQ(from_code.q(), from_file.q());
  // The builder filled in the paths a scene file gives its items.
  EXPECT_EQ(model.beams()[0].path, "beams[0]");
  EXPECT_EQ(model.loads()[0].path, "loads[0]");
}

// The cantilever scene with its beam's fields replaced by `beam` (a JSON object).
std::string WithBeam(const std::string& beam) {
  std::string json = kCantileverScene;
  const size_t begin = json.find("[{\"name\"") + 1, end = json.find("}]", begin) + 1;
  return json.replace(begin, end - begin, beam);
}

// A bad item added in C++ is refused with the message the scene reader gives for the same
// item in a file: both go through the builder's checks.
TEST(LibraryApi, BuilderRejectsWithTheSceneReadersMessages) {
  struct Case {
    std::string beam_json;
    void (*spoil)(BeamSpec*);
    std::string error;
  };
  const std::string head = R"({"name": "c", "start": [0, 0], "direction": [1, 0], "elements": 8, )";
  const std::vector<Case> cases = {
      {head + R"("length": 1, "EA": 1e7, "EI": -1})", [](BeamSpec* b) { b->section.EI = -1; },
       "beams[0].EI: must be >= 0, got -1"},
      {head + R"("length": 1, "EA": 0, "EI": 1})", [](BeamSpec* b) { b->section.EA = 0; },
       "beams[0].EA: must be > 0, got 0"},
      {head + R"("length": -2, "EA": 1e7, "EI": 1})", [](BeamSpec* b) { b->length = -2; },
       "beams[0].length: must be > 0, got -2"},
      {head + R"("length": 1, "EA": 1e7, "EI": 1, "formulation": "euler"})",
       [](BeamSpec* b) { b->section.formulation = "euler"; },
       "beams[0].formulation: unknown formulation \"euler\"; known: chord_frame, gerstmayr_irschik, "
       "berzeri_shabana"},
  };
  for (const Case& c : cases) {
    std::string from_file = "no error", from_code = "no error";
    try {
      ParseScene(WithBeam(c.beam_json));
    } catch (const InputError& error) {
      from_file = error.what();
    }
    try {
      BeamSpec beam = Cantilever();
      c.spoil(&beam);
      ModelBuilder().AddBeam(beam);
    } catch (const InputError& error) {
      from_code = error.what();
    }
    EXPECT_EQ(from_code, c.error);
    EXPECT_EQ(from_file, c.error) << WithBeam(c.beam_json);
  }
}

// Items that refer to others are checked against them: a node past the beam's end, a joint
// whose nodes are apart, gravity without mass, a second name, a driven coordinate with
// nothing to drive.
TEST(LibraryApi, BuilderChecksReferencesAndGeometry) {
  ModelBuilder builder;
  const int b = builder.AddBeam(Cantilever());
  auto message = [](auto add) {
    try {
      add();
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([&] { builder.Node(b, 9); }), "node.node: beam \"c\" has nodes 0..8, got 9");
  EXPECT_EQ(message([&] { builder.Node(3, 0); }), "node.beam: no beam 3 (the model has 1)");
  EXPECT_EQ(message([&] { builder.AddBeam(Cantilever()); }), "beams[1].name: \"c\" is already the name of beams[0]");
  BeamSpec other = Cantilever();
  other.name = "d";
  other.start = Eigen::Vector2d(0, 1);
  const int d = builder.AddBeam(other);
  JointSpec joint;
  joint.a = builder.End(b);
  joint.b = builder.Start(d);
  EXPECT_EQ(message([&] { builder.AddJoint(joint); }),
            "joints[0].nodes: beam \"c\" node 8 is at (1, 0) but beam \"d\" node 0 is at (0, 1); joined nodes must "
            "coincide");
  LoadSpec gravity;
  gravity.type = LoadSpec::Type::kGravity;
  gravity.value = Eigen::Vector2d(0, -9.81);
  EXPECT_EQ(message([&] { builder.AddLoad(gravity); }),
            "loads[0]: gravity acts on rhoA and bodies, but every beam has rhoA = 0 and there are no bodies");
  SupportSpec clamp;
  clamp.node = builder.Start(b);
  builder.AddSupport(clamp);
  DrivenCoordinate driven;
  driven.node = builder.End(b);
  driven.coordinate = kY;
  driven.target = 0;  // the tip's reference y
  builder.DriveCoordinate(driven);
  EXPECT_EQ(message([&] { builder.Build(); }),
            "driven.target: equals the coordinate's reference value 0: nothing to drive");
}

// A free beam translating at v0 under mass-proportional damping c (Rayleigh's alpha) slows
// as v0 exp(-c t) exactly: a rigid motion, no strain. The options handed to Integrate are the
// ones used: the damping (the kinetic energy decays as exp(-2 c t), the dissipation makes up
// the difference), the end time and the sampling interval.
TEST(LibraryApi, IntegrateUsesTheOptionsItIsHanded) {
  ModelBuilder builder;
  BeamSpec beam = Cantilever();
  beam.section.rhoA = 2;
  builder.AddBeam(beam);
  const Model model = builder.Build();
  InitialMotion initial;
  initial.velocity = Eigen::Vector2d(0.5, 0);
  DynamicOptions options;
  options.step_control = DynamicOptions::StepControl::kFixed;  // the time step it sets
  options.end_time = 0.5;
  options.time_step = 1e-3;
  options.output_interval = 0.1;
  options.damping.mass_proportional = 2;
  std::vector<DynamicState> samples;
  const DynamicSummary summary = Integrate(model, options, initial, [&](const DynamicState& s) {
    if (s.sampled) samples.push_back(s);
  });
  ASSERT_TRUE(summary.usable()) << summary.message;
  EXPECT_EQ(summary.time_reached, 0.5);
  ASSERT_EQ(samples.size(), 6u);  // t = 0, 0.1, ..., 0.5
  const double mass = 2 * 1, kinetic0 = 0.5 * mass * 0.25;
  for (const DynamicState& s : samples) {
    const double exact = kinetic0 * std::exp(-2 * 2 * s.t);
    // Generalized-alpha (rho = 1, trapezoidal) on v' = -c v: relative error (c h)^2 t c / 12
    // ~ 4e-7 at t = 0.5, far above round-off and far below the 1e-5 asked.
    EXPECT_NEAR(s.energy.kinetic, exact, 1e-5 * kinetic0) << "t = " << s.t;
    // The energy lost is the energy dissipated (trapezoidal sum of v^T C v over the steps).
    EXPECT_NEAR(s.energy.kinetic + s.energy.dissipated, kinetic0, 1e-5 * kinetic0) << "t = " << s.t;
  }
  // The same run without damping keeps its kinetic energy and dissipates nothing.
  options.damping = DampingOptions();
  samples.clear();
  Integrate(model, options, initial, [&](const DynamicState& s) {
    if (s.sampled) samples.push_back(s);
  });
  ASSERT_FALSE(samples.empty());
  EXPECT_NEAR(samples.back().energy.kinetic, kinetic0, 1e-12 * kinetic0);
  EXPECT_EQ(samples.back().energy.dissipated, 0);
}

// A static solve's observer sees each converged point and may stop the path there: the
// points so far are kept, the status says not converged and the message gives the reason.
TEST(LibraryApi, StaticObserverStopsThePathKeepingIt) {
  ModelBuilder builder;
  const int b = builder.AddBeam(Cantilever());
  SupportSpec clamp;
  clamp.node = builder.Start(b);
  builder.AddSupport(clamp);
  LoadSpec tip;
  tip.node = builder.End(b);
  tip.value = Eigen::Vector2d(0, -3);
  builder.AddLoad(tip);
  const Model model = builder.Build();
  StaticOptions options;
  options.load_steps = 4;
  std::vector<double> seen;
  const StaticSummary summary = SolveStatic(model, options, [&](const PathPoint& point) {
    seen.push_back(point.load_factor);
    if (seen.size() == 2) throw StopRun{"stopped by the test"};
  });
  EXPECT_EQ(summary.status, SolveStatus::kNotConverged);
  EXPECT_EQ(summary.message, "stopped by the test");
  EXPECT_EQ(seen, (std::vector<double>{0.25, 0.5}));
  ASSERT_EQ(summary.path.size(), 3u);  // the reference and the two points seen
  EXPECT_EQ(summary.load_factor, 0.5);
}

// Options outside their rules are refused with the field named, from C++ as from a file.
TEST(LibraryApi, OptionsValidateNamesTheField) {
  StaticOptions statics;
  statics.tolerance = -1;
  EXPECT_THROW(statics.Validate(), InputError);
  try {
    statics.Validate("analysis");
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "analysis.tolerance: must be > 0, got -1");
  }
  DynamicOptions dynamic;
  dynamic.rho_infinity = 2;
  try {
    dynamic.Validate("analysis");
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "analysis.rho_infinity: must be in [0, 1], got 2");
  }
  ModelBuilder builder;
  builder.AddBeam(Cantilever());
  const Model model = builder.Build();
  EXPECT_THROW(SolveStatic(model, statics), InputError);
  EXPECT_THROW(Integrate(model, dynamic), InputError);
}

}  // namespace
}  // namespace ancf
