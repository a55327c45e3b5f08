// The scene reader fills every field of a valid scene, applies the documented defaults, and
// rejects malformed scenes with the exact path and message of the first problem.

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ancf/input_error.h>
#include <ancf/io/scene_reader.h>

namespace ancf {
namespace {

// Beam "a": 4 elements from (0, 0) to (1, 0); beam "b": 2 elements from (1, 0) to (1, 2).
const std::string kBeamA = R"({"name": "a", "start": [0, 0], "direction": [1, 0], "length": 1, "elements": 4,)"
                           R"( "EA": 1e7, "EI": 1})";
const std::string kBeamB = R"({"name": "b", "start": [1, 0], "direction": [0, 1], "length": 2, "elements": 2,)"
                           R"( "EA": 1e7, "EI": 1})";
const std::string kStatic = R"({"type": "static"})";

// A scene with `beams`, `analysis` and then `rest` (", ..." or empty) at the top level.
std::string Text(const std::string& beams, const std::string& rest = "", const std::string& analysis = kStatic) {
  return R"({"beams": [)" + beams + R"(], "analysis": )" + analysis + rest + "}";
}

// `text` with its one occurrence of `from` replaced by `to`. Tables are built before any test
// runs, so a typo in `from` yields a text whose failure names it instead of an assertion.
std::string With(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) {
    return "not exactly one \"" + from + "\" in " + text;
  }
  return text.replace(at, from.size(), to);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseScene(text);
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

// Every field set away from its default, every load, support and joint type.
TEST(SceneReader, ReadsEveryField) {
  const Scene scene = ParseScene(R"({
    "beams": [
      {"name": "a", "start": [0, 0], "direction": [3, 4], "length": 5, "elements": 10,
       "EA": 1e7, "EI": 2, "rhoA": 0.5, "formulation": "gerstmayr_irschik",
       "quadrature": "gauss_4_2", "reference_strain": 0.01, "reference_curvature": 0.2},
      {"name": "b", "start": [3, 4], "end": [5, 4], "length": 2, "elements": 4,
       "EA": 1e6, "EI": 1}
    ],
    "joints": [
      {"type": "rigid", "nodes": [{"beam": "a", "node": "end"}, {"beam": "b", "node": 0}]}
    ],
    "supports": [
      {"type": "clamp", "beam": "a", "node": "start"},
      {"type": "pin", "beam": "b", "node": 4},
      {"type": "fixed", "beam": "b", "node": 2, "coordinates": ["slope_y", "x"]}
    ],
    "loads": [
      {"type": "force", "beam": "a", "node": 5, "value": [1, -2]},
      {"type": "moment", "beam": "b", "node": "end", "value": 6.28},
      {"type": "follower", "beam": "b", "node": 3, "value": [0, -1]},
      {"type": "distributed", "beam": "a", "value": [0, -3]},
      {"type": "gravity", "value": [0, -9.81]}
    ],
    "analysis": {"type": "static", "solver": "ceres", "control": "displacement",
                 "load_factors": [0.25, 0.5, 1], "min_step": 1e-3, "max_iterations": 20,
                 "tolerance": 1e-8,
                 "controlled": {"beam": "b", "node": "end", "coordinate": "slope_y",
                                "target": -0.5}},
    "output": {"nodes": [{"beam": "a", "node": "end"}, {"beam": "b", "node": 1}],
               "shape": false, "load_path": false}
  })");

  ASSERT_EQ(scene.model.spec().beams.size(), 2u);
  const BeamSpec& a = scene.model.spec().beams[0];
  EXPECT_EQ(a.name, "a");
  EXPECT_EQ(a.path, "beams[0]");
  EXPECT_EQ(a.start, Eigen::Vector2d(0, 0));
  EXPECT_NEAR(a.direction.x(), 0.6, 1e-16);
  EXPECT_NEAR(a.direction.y(), 0.8, 1e-16);
  EXPECT_EQ(a.length, 5);
  EXPECT_EQ(a.elements, 10);
  EXPECT_EQ(scene.model.mesh(0).element_length[0], 0.5);
  EXPECT_EQ(a.section.EA, 1e7);
  EXPECT_EQ(a.section.EI, 2);
  EXPECT_EQ(a.section.rhoA, 0.5);
  EXPECT_EQ(a.section.formulation, "gerstmayr_irschik");
  EXPECT_EQ(a.section.quadrature, "gauss_4_2");
  EXPECT_EQ(a.section.reference_strain, 0.01);
  EXPECT_EQ(a.section.reference_curvature, 0.2);
  const BeamSpec& b = scene.model.spec().beams[1];
  EXPECT_EQ(b.name, "b");
  EXPECT_EQ(b.path, "beams[1]");
  EXPECT_EQ(b.start, Eigen::Vector2d(3, 4));
  EXPECT_EQ(b.direction, Eigen::Vector2d(1, 0));
  EXPECT_EQ(b.length, 2);
  EXPECT_EQ(b.elements, 4);
  EXPECT_EQ(scene.model.mesh(1).element_length[0], 0.5);
  EXPECT_EQ(b.section.EA, 1e6);
  EXPECT_EQ(b.section.EI, 1);
  EXPECT_EQ(b.section.rhoA, 0);
  EXPECT_EQ(b.section.formulation, "chord_frame");
  EXPECT_EQ(b.section.quadrature, "");
  EXPECT_EQ(b.section.reference_strain, 0);
  EXPECT_EQ(b.section.reference_curvature, 0);

  ASSERT_EQ(scene.model.spec().joints.size(), 1u);
  const JointSpec& joint = scene.model.spec().joints[0];
  EXPECT_EQ(joint.type, JointSpec::Type::kRigid);
  EXPECT_EQ(joint.path, "joints[0]");
  EXPECT_EQ(joint.a.beam, 0);
  EXPECT_EQ(joint.a.node, 10);
  EXPECT_EQ(joint.a.path, "joints[0].nodes[0]");
  EXPECT_EQ(joint.b.beam, 1);
  EXPECT_EQ(joint.b.node, 0);
  EXPECT_EQ(joint.b.path, "joints[0].nodes[1]");

  ASSERT_EQ(scene.model.spec().supports.size(), 3u);
  EXPECT_EQ(scene.model.spec().supports[0].type, SupportSpec::Type::kClamp);
  EXPECT_EQ(scene.model.spec().supports[0].node.beam, 0);
  EXPECT_EQ(scene.model.spec().supports[0].node.node, 0);
  EXPECT_EQ(scene.model.spec().supports[0].node.path, "supports[0]");
  EXPECT_TRUE(scene.model.spec().supports[0].coordinates.empty());
  EXPECT_EQ(scene.model.spec().supports[0].path, "supports[0]");
  EXPECT_EQ(scene.model.spec().supports[1].type, SupportSpec::Type::kPin);
  EXPECT_EQ(scene.model.spec().supports[1].node.beam, 1);
  EXPECT_EQ(scene.model.spec().supports[1].node.node, 4);
  EXPECT_EQ(scene.model.spec().supports[2].type, SupportSpec::Type::kFixed);
  EXPECT_EQ(scene.model.spec().supports[2].node.node, 2);
  EXPECT_EQ(scene.model.spec().supports[2].coordinates, (std::vector<int>{kSlopeY, kX}));
  EXPECT_EQ(scene.model.spec().supports[2].path, "supports[2]");

  ASSERT_EQ(scene.model.spec().loads.size(), 5u);
  const LoadSpec& force = scene.model.spec().loads[0];
  EXPECT_EQ(force.type, LoadSpec::Type::kForce);
  EXPECT_EQ(force.node.beam, 0);
  EXPECT_EQ(force.node.node, 5);
  EXPECT_EQ(force.node.path, "loads[0]");
  EXPECT_EQ(force.value, Eigen::Vector2d(1, -2));
  EXPECT_EQ(force.path, "loads[0]");
  const LoadSpec& moment = scene.model.spec().loads[1];
  EXPECT_EQ(moment.type, LoadSpec::Type::kMoment);
  EXPECT_EQ(moment.node.beam, 1);
  EXPECT_EQ(moment.node.node, 4);
  EXPECT_EQ(moment.moment, 6.28);
  const LoadSpec& follower = scene.model.spec().loads[2];
  EXPECT_EQ(follower.type, LoadSpec::Type::kFollower);
  EXPECT_EQ(follower.node.node, 3);
  EXPECT_EQ(follower.value, Eigen::Vector2d(0, -1));
  const LoadSpec& distributed = scene.model.spec().loads[3];
  EXPECT_EQ(distributed.type, LoadSpec::Type::kDistributed);
  EXPECT_EQ(distributed.beam, 0);
  EXPECT_EQ(distributed.value, Eigen::Vector2d(0, -3));
  const LoadSpec& gravity = scene.model.spec().loads[4];
  EXPECT_EQ(gravity.type, LoadSpec::Type::kGravity);
  EXPECT_EQ(gravity.beam, -1);
  EXPECT_EQ(gravity.value, Eigen::Vector2d(0, -9.81));
  EXPECT_EQ(gravity.path, "loads[4]");

  EXPECT_EQ(scene.analysis.type, Analysis::Type::kStatic);
  const StaticOptions& analysis = scene.analysis.statics;
  EXPECT_EQ(analysis.solver, StaticOptions::Solver::kCeres);
  EXPECT_EQ(analysis.load_factors, (std::vector<double>{0.25, 0.5, 1}));
  EXPECT_EQ(analysis.min_step, 1e-3);
  EXPECT_EQ(analysis.max_iterations, 20);
  EXPECT_EQ(analysis.tolerance, 1e-8);
  ASSERT_TRUE(scene.model.driven());
  const DrivenCoordinate& driven = *scene.model.driven();
  EXPECT_EQ(driven.node.beam, 1);
  EXPECT_EQ(driven.node.node, 4);
  EXPECT_EQ(driven.node.path, "analysis.controlled");
  EXPECT_EQ(driven.coordinate, kSlopeY);
  EXPECT_EQ(driven.target, -0.5);
  EXPECT_EQ(driven.path, "analysis.controlled");

  const OutputSpec& output = scene.output;
  ASSERT_EQ(output.nodes.size(), 2u);
  EXPECT_EQ(output.nodes[0].beam, 0);
  EXPECT_EQ(output.nodes[0].node, 10);
  EXPECT_EQ(output.nodes[0].path, "output.nodes[0]");
  EXPECT_EQ(output.nodes[1].beam, 1);
  EXPECT_EQ(output.nodes[1].node, 1);
  EXPECT_EQ(output.nodes[1].path, "output.nodes[1]");
  EXPECT_FALSE(output.shape);
  EXPECT_FALSE(output.load_path);
}

// Optional sections and fields take the defaults documented in docs/scene-format.md.
TEST(SceneReader, AppliesDefaults) {
  const Scene scene = ParseScene(Text(kBeamA, "", R"({"type": "static"})"));
  EXPECT_TRUE(scene.model.spec().joints.empty());
  EXPECT_TRUE(scene.model.spec().supports.empty());
  EXPECT_TRUE(scene.model.spec().loads.empty());
  const StaticOptions& analysis = scene.analysis.statics;
  EXPECT_EQ(analysis.solver, StaticOptions::Solver::kNewton);
  EXPECT_FALSE(scene.model.driven());
  EXPECT_TRUE(analysis.load_factors.empty());
  EXPECT_EQ(analysis.load_steps, 1);
  EXPECT_EQ(analysis.min_step, 1e-4);
  EXPECT_EQ(analysis.max_iterations, 50);
  EXPECT_EQ(analysis.tolerance, 1e-10);
  EXPECT_TRUE(scene.output.nodes.empty());
  EXPECT_TRUE(scene.output.shape);
  EXPECT_TRUE(scene.output.load_path);
}

// Arc-length control and its stops; unset fields keep their defaults.
TEST(SceneReader, ReadsArcLengthControl) {
  const char* kLoaded = R"(, "supports": [{"type": "clamp", "beam": "a", "node": "start"}],
      "loads": [{"type": "force", "beam": "a", "node": "end", "value": [0, -1]}])";
  const Scene scene = ParseScene(Text(kBeamA, kLoaded, R"({"type": "static", "control": "arc_length", "load_steps": 8,
      "arc_length": {"target_load_factor": -2, "max_steps": 30, "max_path_length": 5}})"));
  const StaticOptions& options = scene.analysis.statics;
  EXPECT_EQ(options.control, StaticOptions::Control::kArcLength);
  EXPECT_EQ(options.load_steps, 8);
  EXPECT_EQ(options.arc_length.target_load_factor, -2);
  EXPECT_EQ(options.arc_length.max_steps, 30);
  EXPECT_EQ(options.arc_length.max_path_length, 5);
  EXPECT_EQ(options.arc_length.max_step, 0);
  const Scene plain = ParseScene(Text(kBeamA, kLoaded, R"({"type": "static", "control": "arc_length"})"));
  EXPECT_EQ(plain.analysis.statics.arc_length.target_load_factor, 1);
  EXPECT_EQ(plain.analysis.statics.arc_length.max_steps, 0);
}

// A beam given by its end point takes the length |end - start|; a matching length is accepted.
TEST(SceneReader, EndPointGivesLengthAndDirection) {
  const std::string beam =
      With(kBeamA, R"("direction": [1, 0], "length": 1)", R"("end": [-3, 4], "length": 5.000000000001)");
  const Scene scene = ParseScene(Text(beam));
  EXPECT_EQ(scene.model.spec().beams[0].length, 5);
  EXPECT_EQ(scene.model.spec().beams[0].direction, Eigen::Vector2d(-0.6, 0.8));
}

// An arc: nodes on the circle through start tangent to direction, unit tangents there, equal
// elements of length radius |angle| / elements; clockwise for a negative angle.
TEST(SceneReader, ArcPlacesItsNodesOnTheCircle) {
  const Scene scene = ParseScene(Text(R"({"name": "arc", "start": [1, 2], "direction": [0, 2], "radius": 3,)"
                                      R"( "angle": -1.5, "elements": 6, "EA": 1e7, "EI": 1,)"
                                      R"( "formulation": "gerstmayr_irschik", "quadrature": "lobatto_3_3"})"));
  const BeamSpec& arc = scene.model.beams()[0];
  EXPECT_EQ(arc.shape, BeamSpec::Shape::kArc);
  EXPECT_EQ(arc.length, 4.5);
  const Eigen::Vector2d centre(4, 2);  // clockwise from (1, 2) heading +y: centre on the right
  for (int node = 0; node <= 6; ++node) {
    const Eigen::Vector2d p = scene.model.NodePosition(0, node);
    EXPECT_NEAR((p - centre).norm(), 3, 1e-15) << node;
    const double turn = -1.5 * node / 6;  // the tangent turns with the swept angle
    const Eigen::Vector2d t = scene.model.reference().segment<2>(scene.model.RawIndex(0, node, kSlopeX));
    EXPECT_NEAR(t.x(), -std::sin(turn), 1e-15) << node;
    EXPECT_NEAR(t.y(), std::cos(turn), 1e-15) << node;
    if (node < 6) {
      EXPECT_EQ(scene.model.mesh(0).element_length[node], 0.75);
    }
  }
  EXPECT_TRUE(scene.model.elements()[0].element.parameters().reference_shape.has_value());
}

// A general curve: one element per interval, nodes at the points with unit tangents; its
// start, direction and length follow from them (a straight curve: its chord lengths).
TEST(SceneReader, CurveTakesItsPointsAndTangents) {
  const Scene scene = ParseScene(Text(R"({"name": "c", "points": [[0, 0], [1, 0], [3, 0]],)"
                                      R"( "tangents": [[2, 0], [1, 0], [0.5, 0]], "EA": 1e7, "EI": 1})"));
  const BeamSpec& c = scene.model.beams()[0];
  EXPECT_EQ(c.shape, BeamSpec::Shape::kCurve);
  EXPECT_EQ(c.elements, 2);
  EXPECT_EQ(c.start, Eigen::Vector2d(0, 0));
  EXPECT_EQ(c.direction, Eigen::Vector2d(1, 0));
  // The arc lengths of the (straight) Hermite cubics, by quadrature: to a few dozen roundings.
  EXPECT_NEAR(scene.model.mesh(0).element_length[0], 1, 1e-14);
  EXPECT_NEAR(scene.model.mesh(0).element_length[1], 2, 2e-14);
  EXPECT_NEAR(c.length, 3, 3e-14);
  EXPECT_EQ(scene.model.reference().segment<2>(scene.model.RawIndex(0, 2, kSlopeX)), Eigen::Vector2d(1, 0));
}

struct BadScene {
  const char* name;
  std::string text;
  std::string error;
};

void PrintTo(const BadScene& c, std::ostream* out) {
  *out << c.name;
}

class SceneReaderRejects : public ::testing::TestWithParam<BadScene> {};

// The first problem is reported with its JSON path, the rule and the offending value.
TEST_P(SceneReaderRejects, WithExactMessage) {
  EXPECT_EQ(ErrorOf(GetParam().text), GetParam().error) << GetParam().text;
}

const std::string kAB = kBeamA + ", " + kBeamB;
const std::string kMassiveA = With(kBeamA, R"("EI": 1)", R"("EI": 1, "rhoA": 2)");

// A load list holding `load`, on beams a and b.
std::string Load(const std::string& load) {
  return Text(kAB, R"(, "loads": [)" + load + "]");
}
std::string Support(const std::string& support) {
  return Text(kAB, R"(, "supports": [)" + support + "]");
}
std::string Analysis(const std::string& analysis) {
  return Text(kAB, "", analysis);
}
// A dynamic scene of the massive beam "a" with `rest`; kHub adds a body "h" at the origin.
std::string Dynamic(const std::string& rest) {
  return Text(kMassiveA, rest, R"({"type": "dynamic"})");
}
const std::string kHub = R"(, "bodies": [{"name": "h", "position": [0, 0], "mass": 1, "inertia": 1}])";

const BadScene kBadScenes[] = {
    {"syntax_error", "{\"beams\": [\n  {\"name\": \"a\",, }]}",
     "scene: parse error at line 2, column 16: syntax error while parsing object key - "
     "unexpected ','; expected string literal"},
    {"number_overflow", Text(With(kBeamA, "1e7", "1e400")),
     "beams[0].EA: the number 1e400 overflows a double (beyond 1.7976931348623157e+308 in magnitude)"},
    {"repeated_field_in_array",
     Load(R"({"type": "force", "beam": "a", "node": 1, "value": [0, 1]},)"
          R"( {"type": "moment", "beam": "a", "type": "force"})"),
     "loads[1].type: field given twice"},
    {"top_level_not_object", "[1, 2]", "scene: must be an object, got [1,2]"},
    {"unknown_top_level_field", Text(kBeamA, R"(, "beam": [])"),
     "beam: unknown field; known: beams, bodies, joints, supports, loads, drives, analysis, initial, output"},
    {"arc_with_length", Text(With(kBeamA, R"("length": 1)", R"("length": 1, "radius": 1, "angle": 1)")),
     "beams[0].length: does not apply to an arc (its length is radius |angle|)"},
    {"arc_without_angle", Text(With(kBeamA, R"("length": 1)", R"("radius": 1)")),
     "beams[0].angle: required field missing"},
    {"arc_zero_angle", Text(With(kBeamA, R"("length": 1)", R"("radius": 1, "angle": 0)")),
     "beams[0].angle: must not be 0 (a straight beam has no radius)"},
    {"arc_negative_radius", Text(With(kBeamA, R"("length": 1)", R"("radius": -2, "angle": 1)")),
     "beams[0].radius: must be > 0, got -2"},
    {"curve_with_start",
     Text(
         R"({"name": "c", "start": [0, 0], "points": [[0, 0], [1, 0]], "tangents": [[1, 0], [1, 0]], "EA": 1, "EI": 1})"),
     "beams[0].start: does not apply to a curve (its points and tangents place it, one element per interval)"},
    {"curve_one_point", Text(R"({"name": "c", "points": [[0, 0]], "tangents": [[1, 0]], "EA": 1, "EI": 1})"),
     "beams[0].points: must list at least 2 points, got 1"},
    {"curve_tangent_count",
     Text(R"({"name": "c", "points": [[0, 0], [1, 0]], "tangents": [[1, 0]], "EA": 1, "EI": 1})"),
     "beams[0].tangents: must give one tangent per point (2), got 1"},
    {"curve_zero_tangent",
     Text(R"({"name": "c", "points": [[0, 0], [1, 0]], "tangents": [[1, 0], [0, 0]], "EA": 1, "EI": 1})"),
     "beams[0].tangents[1]: must be a nonzero finite direction, got (0, 0)"},
    {"curve_repeated_point",
     Text(R"({"name": "c", "points": [[0, 0], [0, 0]], "tangents": [[1, 0], [1, 0]], "EA": 1, "EI": 1})"),
     "beams[0].points[1]: equals the previous point (0, 0)"},
    {"curve_turning_back",
     Text(R"({"name": "c", "points": [[0, 0], [1, 0]], "tangents": [[-1, 0], [-1, 0]], "EA": 1, "EI": 1})"),
     "beams[0].tangents[0]: turns 90 degrees or more from the chord from points[0] to points[1]; add points "
     "between them"},
    {"curved_reference_curvature",
     Text(R"({"name": "c", "points": [[0, 0], [1, 0]], "tangents": [[1, 0], [1, 0.5]], "EA": 1, "EI": 1,)"
          R"( "formulation": "gerstmayr_irschik", "reference_curvature": 0.5})"),
     "beams[0].reference_curvature: a curved beam is stress-free in its own shape; got 0.5"},
    {"unknown_beam_field", Text(With(kBeamA, R"("EI": 1)", R"("EIx": 1)")),
     "beams[0].EIx: unknown field; known: name, start, direction, end, length, elements, radius, "
     "angle, points, tangents, EA, EI, rhoA, formulation, quadrature, reference_strain, reference_curvature"},
    {"unknown_output_node_field", Text(kBeamA, R"(, "output": {"nodes": [{"beam": "a", "nod": 1}]})"),
     "output.nodes[0].nod: unknown field; known: beam, node"},
    {"repeated_field", Text(With(kBeamA, R"("EI": 1)", R"("EI": 1, "EI": 2)")), "beams[0].EI: field given twice"},
    {"wrong_type_number", Text(With(kBeamA, "1e7", R"("abc")")), R"(beams[0].EA: must be a number, got "abc")"},
    {"wrong_type_vector", Text(With(kBeamA, "[0, 0]", "[0]")),
     "beams[0].start: must be an array of 2 numbers, got [0]"},
    {"wrong_type_bool", Text(kBeamA, R"(, "output": {"shape": 1})"), "output.shape: must be true or false, got 1"},
    {"wrong_type_array", Text(kBeamA, R"(, "loads": {})"), "loads: must be an array, got {}"},
    {"missing_required", Text(With(kBeamA, R"("EA": 1e7, )", "")), "beams[0].EA: required field missing"},
    {"missing_beams", R"({"analysis": {"type": "static"}})", "beams: required field missing"},
    {"missing_analysis", R"({"beams": [)" + kBeamA + "]}", "analysis: required field missing"},
    {"empty_beams", Text(""), "beams: at least one beam required"},
    {"empty_name", Text(With(kBeamA, R"("a")", R"("")")), "beams[0].name: must not be empty"},
    {"duplicate_beam_name", Text(kBeamA + ", " + With(kBeamB, R"("b")", R"("a")")),
     R"(beams[1].name: "a" is already the name of beams[0])"},
    {"length_zero", Text(With(kBeamA, R"("length": 1)", R"("length": 0)")), "beams[0].length: must be > 0, got 0"},
    {"length_disagrees_with_end",
     Text(With(kBeamA, R"("direction": [1, 0], "length": 1)", R"("end": [3, 4], "length": 4)")),
     "beams[0].length: 4 disagrees with |end - start| = 5"},
    {"direction_and_end", Text(With(kBeamA, R"("length": 1)", R"("end": [1, 0])")),
     "beams[0]: give direction or end, not both"},
    {"neither_direction_nor_end", Text(With(kBeamA, R"("direction": [1, 0], )", "")),
     "beams[0]: direction or end required"},
    {"zero_direction", Text(With(kBeamA, "[1, 0]", "[0, 0]")), "beams[0].direction: must not be zero, got [0,0]"},
    {"end_at_start", Text(With(kBeamA, R"("direction": [1, 0], "length": 1)", R"("end": [0, 0])")),
     "beams[0].end: must differ from start, got [0,0]"},
    {"end_too_far",
     Text(With(kBeamA, R"("start": [0, 0], "direction": [1, 0], "length": 1)",
               R"("start": [-1e308, 0], "end": [1e308, 0])")),
     "beams[0].end: |end - start| overflows, got [1e+308,0]"},
    {"elements_zero", Text(With(kBeamA, R"("elements": 4)", R"("elements": 0)")),
     "beams[0].elements: must be >= 1, got 0"},
    {"elements_fractional", Text(With(kBeamA, R"("elements": 4)", R"("elements": 2.5)")),
     "beams[0].elements: must be an integer, got 2.5"},
    {"EI_negative", Text(With(kBeamA, R"("EI": 1)", R"("EI": -1)")), "beams[0].EI: must be >= 0, got -1"},
    {"unknown_formulation", Text(With(kBeamA, R"("EI": 1)", R"("EI": 1, "formulation": "euler")")),
     R"(beams[0].formulation: unknown formulation "euler"; known: chord_frame, )"
     "gerstmayr_irschik, berzeri_shabana"},
    {"node_out_of_range", Support(R"({"type": "clamp", "beam": "a", "node": 5})"),
     R"(supports[0].node: beam "a" has nodes 0..4, got 5)"},
    {"node_negative", Load(R"({"type": "force", "beam": "b", "node": -1, "value": [0, 1]})"),
     R"(loads[0].node: beam "b" has nodes 0..2, got -1)"},
    {"node_name_unknown", Load(R"({"type": "force", "beam": "a", "node": "tip", "value": [0, 1]})"),
     R"(loads[0].node: must be an integer, "start" or "end", got "tip")"},
    {"unknown_beam", Load(R"({"type": "moment", "beam": "x", "node": "end", "value": 1})"),
     R"(loads[0].beam: no beam named "x"; beams: a, b)"},
    {"joint_nodes_apart",
     Text(kAB, R"(, "joints": [{"type": "revolute", "nodes": [{"beam": "a", "node": "end"},)"
               R"( {"beam": "b", "node": 1}]}])"),
     R"(joints[0].nodes: beam "a" node 4 is at (1, 0) but beam "b" node 1 is at (1, 1); )"
     "joined nodes must coincide"},
    {"joint_three_nodes",
     Text(kAB, R"(, "joints": [{"type": "rigid", "nodes": [{"beam": "a", "node": "end"},)"
               R"( {"beam": "b", "node": 0}, {"beam": "b", "node": 0}]}])"),
     "joints[0].nodes: must list exactly 2 nodes, got 3"},
    {"joint_unknown_type", Text(kAB, R"(, "joints": [{"type": "weld", "nodes": []}])"),
     R"(joints[0].type: unknown type "weld"; known: revolute, rigid, prismatic)"},
    {"fixed_without_coordinates", Support(R"({"type": "fixed", "beam": "a", "node": 0})"),
     "supports[0].coordinates: required field missing"},
    {"fixed_bad_coordinate", Support(R"({"type": "fixed", "beam": "a", "node": 0, "coordinates": ["x", "z"]})"),
     R"(supports[0].coordinates[1]: unknown coordinate "z"; known: x, y, slope_x, slope_y)"},
    {"fixed_repeated_coordinate", Support(R"({"type": "fixed", "beam": "a", "node": 0, "coordinates": ["y", "y"]})"),
     R"(supports[0].coordinates[1]: coordinate "y" listed twice)"},
    {"clamp_with_coordinates", Support(R"({"type": "clamp", "beam": "a", "node": 0, "coordinates": ["x"]})"),
     R"(supports[0].coordinates: only a "fixed" support takes coordinates)"},
    {"moment_vector", Load(R"({"type": "moment", "beam": "a", "node": "end", "value": [0, 1]})"),
     "loads[0].value: must be a number, got [0,1]"},
    {"distributed_with_node", Load(R"({"type": "distributed", "beam": "a", "node": 1, "value": [0, 1]})"),
     "loads[0].node: a distributed load acts on the whole beam and takes no node"},
    {"gravity_with_beam", Text(kMassiveA, R"(, "loads": [{"type": "gravity", "beam": "a", "value": [0, -9.81]}])"),
     "loads[0].beam: gravity acts on every beam and takes no beam"},
    {"gravity_without_mass", Load(R"({"type": "gravity", "value": [0, -9.81]})"),
     "loads[0]: gravity acts on rhoA and bodies, but every beam has rhoA = 0 and there are no bodies"},
    {"unknown_analysis_type", Analysis(R"({"type": "transient"})"),
     R"(analysis.type: unknown type "transient"; known: static, modes, dynamic, buckling)"},
    {"unknown_analysis_field", Analysis(R"({"type": "static", "steps": 4})"),
     "analysis.steps: unknown field; known: type, solver, control, load_steps, load_factors, "
     "min_step, max_iterations, tolerance, controlled, ceres, modes, preload, eigen_method, arc_length"},
    {"arc_length_without_its_control", Analysis(R"({"type": "static", "arc_length": {"max_steps": 3}})"),
     R"(analysis.arc_length: only "arc_length" control takes arc_length options)"},
    {"arc_length_unknown_field",
     Analysis(R"({"type": "static", "control": "arc_length", "arc_length": {"target": 2}})"),
     "analysis.arc_length.target: unknown field; known: target_load_factor, max_steps, max_path_length, max_step"},
    {"arc_length_negative_steps",
     Analysis(R"({"type": "static", "control": "arc_length", "arc_length": {"max_steps": -1}})"),
     "analysis.arc_length.max_steps: must be >= 0, got -1"},
    {"arc_length_negative_path",
     Analysis(R"({"type": "static", "control": "arc_length", "arc_length": {"max_path_length": -1}})"),
     "analysis.arc_length.max_path_length: must be 0 (no limit) or positive up to 1000000, got -1"},
    {"arc_length_with_ceres", Analysis(R"({"type": "static", "control": "arc_length", "solver": "ceres"})"),
     "analysis.solver: arc-length continuation runs on Newton only"},
    {"preload_in_modes", Analysis(R"({"type": "modes", "preload": 0.5})"),
     "analysis.preload: only a \"buckling\" analysis takes a preload"},
    {"preload_negative", Analysis(R"({"type": "buckling", "preload": -1})"), "analysis.preload: must be >= 0, got -1"},
    {"eigen_method_unknown", Analysis(R"({"type": "buckling", "eigen_method": "arnoldi"})"),
     R"(analysis.eigen_method: unknown eigen_method "arnoldi"; known: auto, dense, sparse)"},
    {"eigen_method_in_static", Analysis(R"({"type": "static", "eigen_method": "dense"})"),
     "analysis.eigen_method: only a \"modes\" or \"buckling\" analysis takes an eigen method"},
    {"unknown_solver", Analysis(R"({"type": "static", "solver": "lbfgs"})"),
     R"(analysis.solver: unknown solver "lbfgs"; known: newton, ceres)"},
    {"load_steps_zero", Analysis(R"({"type": "static", "load_steps": 0})"), "analysis.load_steps: must be >= 1, got 0"},
    {"load_factors_and_steps", Analysis(R"({"type": "static", "load_steps": 2, "load_factors": [1]})"),
     "analysis.load_steps: give load_steps or load_factors, not both"},
    {"ceres_options_without_ceres", Analysis(R"({"type": "static", "ceres": {"form": "energy"}})"),
     "analysis.ceres: only the \"ceres\" solver takes ceres options"},
    {"ceres_unknown_linear_solver",
     Analysis(R"({"type": "static", "solver": "ceres", "ceres": {"linear_solver": "lu"}})"),
     "analysis.ceres.linear_solver: unknown linear_solver \"lu\"; known: sparse_normal_cholesky, "
     "dense_qr, dense_normal_cholesky, cgnr"},
    {"ceres_dogleg_with_cgnr",
     Analysis(R"({"type": "static", "solver": "ceres", "ceres": {"linear_solver": "cgnr", "trust_region": "dogleg"}})"),
     "analysis.ceres.trust_region: dogleg needs a factorizing linear solver, not \"cgnr\""},
    {"dynamic_rho_out_of_range", Analysis(R"({"type": "dynamic", "rho_infinity": 1.5})"),
     "analysis.rho_infinity: must be in [0, 1], got 1.5"},
    {"dynamic_static_field", Analysis(R"({"type": "dynamic", "load_steps": 4})"),
     "analysis.load_steps: unknown field; known: type, integrator, end_time, time_step, min_time_step, "
     "rho_infinity, max_iterations, tolerance, output_interval, max_steps, relative_tolerance, "
     "absolute_tolerance, damping, modified_newton, step_control, max_time_step, numerical_dissipation"},
    {"body_negative_mass", Dynamic(R"(, "bodies": [{"name": "h", "position": [0, 0], "mass": -1, "inertia": 1}])"),
     "bodies[0].mass: must be > 0, got -1"},
    {"joint_unknown_body",
     Dynamic(kHub + R"(, "joints": [{"type": "revolute", "points": [{"body": "x"}, {"ground": [0, 0]}]}])"),
     R"(joints[0].points[0].body: no body named "x"; bodies: h)"},
    {"joint_points_both_nodes",
     Dynamic(R"(, "joints": [{"type": "revolute", "points": [{"beam": "a", "node": 0}, {"beam": "a", "node": 1}]}])"),
     R"(joints[0].points: joins two beam nodes: list them as "nodes" (eliminated exactly, no multipliers))"},
    {"prismatic_without_axis",
     Dynamic(kHub + R"(, "joints": [{"type": "prismatic", "points": [{"body": "h"}, {"ground": [0, 0]}]}])"),
     "joints[0].axis: required field missing"},
    {"prismatic_with_nodes",
     Dynamic(R"(, "joints": [{"type": "prismatic", "nodes": [{"beam": "a", "node": 0}, {"beam": "a", "node": 1}]}])"),
     R"(joints[0].type: a prismatic joint takes "points" (a point and the body or ground it slides on))"},
    {"revolute_points_apart",
     Dynamic(kHub +
             R"(, "joints": [{"type": "revolute", "points": [{"body": "h", "point": [0.5, 0]}, {"ground": [0, 0]}]}])"),
     R"(joints[0].points: body "h" point (0.5, 0) is at (0.5, 0) but ground point (0, 0) is at (0, 0); joined points must coincide)"},
    {"drive_not_starting_at_zero",
     Dynamic(kHub + R"(, "drives": [{"body": "h", "function": {"type": "constant", "value": 2}}])"),
     "drives[0].function: must be 0 at t = 0 (the body starts at its reference), got 2"},
    {"function_foreign_field",
     Dynamic(kHub + R"(, "drives": [{"body": "h", "function": {"type": "ramp", "speed": 1}}])"),
     R"(drives[0].function.speed: a "ramp" function takes rate, not speed)"},
    {"table_not_increasing",
     Dynamic(
         R"(, "loads": [{"type": "force", "beam": "a", "node": 1, "value": [0, 1], "time_function": {"type": "table", "points": [[0, 0], [0, 1]]}}])"),
     "loads[0].time_function.points[1]: t must exceed the previous point's 0, got 0"},
    {"bodies_in_static_scene", Text(kMassiveA, kHub), R"(bodies: rigid bodies need a "dynamic" analysis)"},
    {"time_function_in_static_scene",
     Text(
         kMassiveA,
         R"(, "loads": [{"type": "force", "beam": "a", "node": 1, "value": [0, 1], "time_function": {"type": "ramp", "rate": 1}}])"),
     R"(loads[0].time_function: only a "dynamic" analysis takes time functions)"},
    {"body_output_in_static_scene", Text(kMassiveA, R"(, "output": {"bodies": ["h"]})"),
     R"(output.bodies: only a "dynamic" analysis writes this output)"},
    {"tolerance_for_a_fixed_step",
     Analysis(R"({"type": "dynamic", "step_control": "fixed", "relative_tolerance": 1e-6})"),
     R"(analysis.relative_tolerance: a fixed step ("step_control": "fixed") takes no error tolerances)"},
    {"tolerance_for_rk4", Analysis(R"({"type": "dynamic", "integrator": "rk4", "absolute_tolerance": 1e-6})"),
     "analysis.absolute_tolerance: rk4 takes a fixed step and no error tolerances"},
    {"step_control_for_rk4", Analysis(R"({"type": "dynamic", "integrator": "rk4", "step_control": "error"})"),
     "analysis.step_control: the explicit schemes' step control is fixed: rk4 fixed, dopri5 error"},
    {"step_control_unknown", Analysis(R"({"type": "dynamic", "step_control": "adaptive"})"),
     "analysis.step_control: unknown step_control \"adaptive\"; known: automatic, error, fixed"},
    {"max_time_step_below_time_step", Analysis(R"({"type": "dynamic", "time_step": 0.01, "max_time_step": 0.001})"),
     "analysis.max_time_step: must be 0 (no limit) or at least time_step 0.01, got 0.001"},
    {"max_time_step_for_a_fixed_step",
     Analysis(R"({"type": "dynamic", "step_control": "fixed", "max_time_step": 0.1})"),
     R"(analysis.max_time_step: a fixed step ("step_control": "fixed") takes no error tolerances)"},
    {"numerical_dissipation_for_generalized_alpha", Analysis(R"({"type": "dynamic", "numerical_dissipation": 0.5})"),
     R"(analysis.numerical_dissipation: only "energy_momentum" takes numerical_dissipation)"},
    {"numerical_dissipation_out_of_range",
     Analysis(R"({"type": "dynamic", "integrator": "energy_momentum", "numerical_dissipation": 20})"),
     "analysis.numerical_dissipation: must be in [0, 10], got 20"},
    {"rho_for_energy_momentum",
     Analysis(R"({"type": "dynamic", "integrator": "energy_momentum", "rho_infinity": 0.5})"),
     R"(analysis.rho_infinity: only "generalized_alpha" takes rho_infinity)"},
    {"rho_for_rk4", Analysis(R"({"type": "dynamic", "integrator": "rk4", "rho_infinity": 0.5})"),
     R"(analysis.rho_infinity: only "generalized_alpha" takes rho_infinity)"},
    {"damping_negative", Analysis(R"({"type": "dynamic", "damping": {"strain_rate": -1}})"),
     "analysis.damping.strain_rate: must be >= 0, got -1"},
    // Found by fuzzing (fuzz/crashes/): a NUL in a key cut the message short; deep nesting
    // cost O(depth^2); a denormal element length was reported as 0.
    {"nul_in_field_name", Text(With(kBeamA, R"("EI": 1)", R"("EI": 1, "\u0000": 1)")),
     R"(beams[0]."\u0000": unknown field; known: name, start, direction, end, length, elements, radius, angle, points, tangents, EA, EI, rhoA, )"
     "formulation, quadrature, reference_strain, reference_curvature"},
    {"nested_too_deep", std::string(100, '[') + std::string(100, ']'),
     "scene: nested deeper than 64 levels: not a scene"},
    {"element_length_underflows", Text(With(kBeamA, R"("length": 1)", R"("length": 2e-30)")),
     "beams[0].length: the element length 2e-30 / 4 = 5e-31 is below 1e-30"},
    {"initial_in_static_scene", Text(kAB, R"(, "initial": {"angular_velocity": 1})"),
     "initial: only a \"dynamic\" analysis takes initial velocities"},
    {"too_many_elements", Text(With(kBeamA, R"("elements": 4)", R"("elements": 2000000000)")),
     "beams[0].elements: at most 2000000, got 2000000000"},
    // Ranges (docs/scene-format.md, "Ranges"): tolerances, counts and what a run keeps.
    {"static_tolerance_huge", Analysis(R"({"type": "static", "tolerance": 1e308})"),
     "analysis.tolerance: must be in [1e-16, 0.001], got 1e+308"},
    {"static_tolerance_loose", Analysis(R"({"type": "static", "tolerance": 0.5})"),
     "analysis.tolerance: must be in [1e-16, 0.001], got 0.5"},
    {"static_tolerance_below_round_off", Analysis(R"({"type": "static", "tolerance": 1e-17})"),
     "analysis.tolerance: must be in [1e-16, 0.001], got 1e-17"},
    {"dynamic_tolerance_loose", Analysis(R"({"type": "dynamic", "tolerance": 0.01})"),
     "analysis.tolerance: must be in [1e-16, 0.001], got 0.01"},
    {"relative_tolerance_loose", Analysis(R"({"type": "dynamic", "integrator": "dopri5", "relative_tolerance": 0.5})"),
     "analysis.relative_tolerance: must be in [1e-13, 0.01], got 0.5"},
    {"absolute_tolerance_below_round_off",
     Analysis(R"({"type": "dynamic", "integrator": "dopri5", "absolute_tolerance": 1e-20})"),
     "analysis.absolute_tolerance: must be in [1e-16, 0.01], got 1e-20"},
    {"min_step_below_resolution", Analysis(R"({"type": "static", "min_step": 1e-20})"),
     "analysis.min_step: must be in [1e-12, 1], got 1e-20"},
    {"load_steps_beyond_cap", Analysis(R"({"type": "static", "load_steps": 1e9})"),
     "analysis.load_steps: at most 1000000 (each converged step keeps a state), got 1000000000"},
    {"load_path_beyond_budget",
     Text(With(kBeamA, R"("elements": 4)", R"("elements": 20000)"), "", R"({"type": "static", "load_steps": 2000})"),
     "analysis.load_steps: the load path would keep 2001 states of 80004 dofs, 1.28 GB, more than the 1.07 GB "
     "budget"},
    {"static_max_iterations_beyond_cap", Analysis(R"({"type": "static", "max_iterations": 5000})"),
     "analysis.max_iterations: at most 1000 (Newton converges in a few or not at all), got 5000"},
    {"dynamic_steps_beyond_max_steps",
     Analysis(R"({"type": "dynamic", "step_control": "fixed", "end_time": 1e6, "time_step": 1e-3})"),
     "analysis.time_step: end_time / time_step = 1000000000 steps, more than max_steps 10000000"},
    {"dynamic_samples_every_step",
     Analysis(R"({"type": "dynamic", "step_control": "fixed", "end_time": 2000, "time_step": 1e-3})"),
     "analysis.time_step: end_time / time_step = 2000000 samples, at most 1000000 (each keeps a row of "
     "time_series in memory): sample less often with output_interval"},
    {"dynamic_samples_by_interval", Analysis(R"({"type": "dynamic", "end_time": 100, "output_interval": 1e-5})"),
     "analysis.output_interval: end_time / output_interval = 10000000 samples, at most 1000000 (each keeps a row "
     "of time_series in memory): sample less often with output_interval"},
    {"max_steps_beyond_int_counters", Analysis(R"({"type": "dynamic", "max_steps": 2000000000})"),
     "analysis.max_steps: at most 1000000000 (the step counters are int), got 2000000000"},
    {"min_time_step_below_t_rounding",
     Analysis(R"({"type": "dynamic", "end_time": 1e10, "time_step": 1, "min_time_step": 1e-9})"),
     "analysis.min_time_step: must be >= 1e-15 end_time = 1e-05 (t's rounding near end_time), got 1e-09"},
    // Physical magnitudes, and number literals a double cannot hold.
    {"EA_huge", Text(With(kBeamA, "1e7", "1e308")), "beams[0].EA: must be in [1e-30, 1e+30], got 1e+308"},
    {"EI_tiny", Text(With(kBeamA, R"("EI": 1)", R"("EI": 1e-40)")),
     "beams[0].EI: must be 0 or in [1e-30, 1e+30], got 1e-40"},
    {"rhoA_huge", Text(With(kBeamA, R"("EI": 1)", R"("EI": 1, "rhoA": 1e31)")),
     "beams[0].rhoA: must be 0 or in [1e-30, 1e+30], got 1e+31"},
    {"EI_literal_underflows", Text(With(kBeamA, R"("EI": 1)", R"("EI": 1e-400)")),
     "beams[0].EI: the number 1e-400 underflows a double (nonzero, below 2.2250738585072014e-308 in magnitude)"},
    {"load_literal_subnormal", Load(R"({"type": "force", "beam": "a", "node": 1, "value": [0, 4e-310]})"),
     "loads[0].value[1]: the number 4e-310 underflows a double (nonzero, below 2.2250738585072014e-308 in "
     "magnitude)"},
    {"zero_literal_accepted_but_length_zero", Text(With(kBeamA, R"("length": 1)", R"("length": 0e-400)")),
     "beams[0].length: must be > 0, got 0"},
    {"bending_below_round_off", Text(With(kBeamA, R"("EI": 1)", R"("EI": 1e-9)")),
     "beams[0].EI: EA L^3/(EI l) = 4e+16 (L = 1, element l = 0.25) exceeds 1e14: the bending stiffness drowns in "
     "the round-off of the axial one (EI = 0 makes a string), got 1e-09"},
    {"force_huge", Load(R"({"type": "force", "beam": "a", "node": 1, "value": [0, 1e31]})"),
     "loads[0].value: must be within +-1e+30, got (0, 1e+31)"},
    {"start_huge", Text(With(kBeamA, R"("start": [0, 0])", R"("start": [1e31, 0])")),
     "beams[0].start: must be within +-1e+30, got (1e+31, 0)"},
    // Names that CSV files cannot carry.
    {"name_with_newline", Text(With(kBeamA, R"("name": "a")", R"("name": "a\nb")")),
     R"(beams[0].name: must not contain control characters (newline, tab, ...), got "a\nb")"},
    {"name_too_long", Text(With(kBeamA, R"("name": "a")", "\"name\": \"" + std::string(129, 'x') + "\"")),
     "beams[0].name: at most 128 bytes, got 129"},
    {"elements_beyond_model_cap",
     Text(With(kBeamA, R"("elements": 4)", R"("elements": 1500000)") + ", " +
          With(kBeamB, R"("elements": 2)", R"("elements": 1000000)")),
     "beams[1].elements: the model would have 2500000 elements, at most 2000000 (all beams together), got 1000000 "
     "here"},
    // A conflict names the constraints the driven coordinate's expression came from.
    {"driven_conflicts_with_support",
     Text(kBeamA, R"(, "supports": [{"type": "clamp", "beam": "a", "node": 0}])",
          R"({"type": "static", "control": "displacement", "controlled": {"beam": "a", "node": 0,)"
          R"( "coordinate": "x", "target": 1}})"),
     "analysis.controlled: the driven coordinate conflicts with supports[0]"},
    {"driven_conflicts_through_joint",
     Text(kAB,
          R"(, "joints": [{"type": "revolute", "nodes": [{"beam": "a", "node": "end"}, {"beam": "b", "node": 0}]}],)"
          R"( "supports": [{"type": "clamp", "beam": "a", "node": 0}, {"type": "pin", "beam": "b", "node": 0}])",
          R"({"type": "static", "control": "displacement", "controlled": {"beam": "a", "node": "end",)"
          R"( "coordinate": "y", "target": 1}})"),
     "analysis.controlled: the driven coordinate conflicts with joints[0] and supports[1]"},
    {"load_factors_not_increasing", Analysis(R"({"type": "static", "load_factors": [0.5, 0.5, 1]})"),
     "analysis.load_factors[1]: must exceed the previous factor 0.5, got 0.5"},
    {"load_factors_not_ending_at_1", Analysis(R"({"type": "static", "load_factors": [0.5, 0.9]})"),
     "analysis.load_factors[1]: the last load factor must be 1, got 0.9"},
    {"load_factor_zero", Analysis(R"({"type": "static", "load_factors": [0, 1]})"),
     "analysis.load_factors[0]: must be in (0, 1], got 0"},
    {"max_iterations_zero", Analysis(R"({"type": "static", "max_iterations": 0})"),
     "analysis.max_iterations: must be >= 1, got 0"},
    {"tolerance_negative", Analysis(R"({"type": "static", "tolerance": -1e-10})"),
     "analysis.tolerance: must be > 0, got -1e-10"},
    {"displacement_control_without_controlled", Analysis(R"({"type": "static", "control": "displacement"})"),
     R"(analysis.controlled: required when control is "displacement")"},
    {"load_control_with_controlled",
     Analysis(R"({"type": "static", "controlled": {"beam": "a", "node": "end",)"
              R"( "coordinate": "y", "target": 1}})"),
     R"(analysis.controlled: only "displacement" control takes a controlled node)"},
    {"controlled_bad_coordinate",
     Analysis(R"({"type": "static", "control": "displacement", "controlled": {"beam": "a",)"
              R"( "node": "end", "coordinate": "z", "target": 1}})"),
     R"(analysis.controlled.coordinate: unknown coordinate "z"; known: x, y, slope_x, slope_y)"},
};

INSTANTIATE_TEST_SUITE_P(Malformed, SceneReaderRejects, ::testing::ValuesIn(kBadScenes),
                         [](const ::testing::TestParamInfo<BadScene>& info) { return std::string(info.param.name); });

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "scene_reader_test_" + name;
}

// Files are read whole; errors in reading or parsing them carry the file name as path.
TEST(SceneReader, ReadsFiles) {
  const std::string good = TempPath("good.json");
  std::ofstream(good) << Text(kBeamA);
  EXPECT_EQ(ReadSceneFile(good).model.beams().at(0).name, "a");

  const std::string bad = TempPath("bad.json");
  std::ofstream(bad) << "{";
  try {
    ReadSceneFile(bad);
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), bad);
  }
  std::remove(good.c_str());
  std::remove(bad.c_str());

  const std::string missing = TempPath("missing.json");
  try {
    ReadSceneFile(missing);
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()), missing + ": cannot open: No such file or directory");
  }
  try {
    ReadSceneFile(::testing::TempDir());
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()), ::testing::TempDir() + ": cannot be read");
  }
}

// Every ```json block of the format reference is a valid scene, so the documentation cannot
// drift from the reader.
TEST(SceneReader, DocumentedExamplesParse) {
  const std::string source = __FILE__;
  const std::string doc = source.substr(0, source.rfind("/tests/")) + "/docs/scene-format.md";
  std::ifstream in(doc);
  ASSERT_TRUE(in) << doc;
  std::stringstream text;
  text << in.rdbuf();
  const std::string markdown = text.str();
  int examples = 0;
  for (size_t at = markdown.find("```json\n"); at != std::string::npos; at = markdown.find("```json\n", at)) {
    const size_t begin = at + 8;
    const size_t end = markdown.find("```", begin);
    ASSERT_NE(end, std::string::npos);
    try {
      ParseScene(markdown.substr(begin, end - begin), doc);
    } catch (const InputError& error) {
      ADD_FAILURE() << "example " << examples << ": " << error.what();
    }
    ++examples;
    at = end + 3;
  }
  EXPECT_GE(examples, 1);
}

}  // namespace
}  // namespace ancf
