// The result files a ParaView or spreadsheet user reads, against independent references: VTK
// point data of bent and stretched beams against the closed forms (docs/dynamics.md,
// "Outputs"), the series' entries, CSV quoting read back by an RFC 4180 reader, the strain
// sanity check, the dynamic summary's momentum rules, and the time column of fixed-step runs.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <ancf/io/dynamic_output.h>
#include <ancf/io/scene_reader.h>
#include <ancf/io/static_output.h>
#include <ancf/solvers/modes.h>

#include "io/csv.h"
#include "io/vtk_files.h"
#include "model/beam_sampling.h"

namespace ancf {
namespace {

// A fresh, empty folder for one test's files.
std::string Folder(const std::string& name) {
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / ("result_files_test_" + name);
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path.string();
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The numbers of the DataArray named `name` in VTK XML text.
std::vector<double> VtkArray(const std::string& xml, const std::string& name) {
  const size_t at = xml.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return {};
  const size_t begin = xml.find('>', at) + 1, end = xml.find("</DataArray>", begin);
  std::istringstream in(xml.substr(begin, end - begin));
  std::vector<double> values;
  for (double v; in >> v;) values.push_back(v);
  return values;
}

// The (timestep, file) entries of a .pvd collection (plain scanning: GCC 12 flags std::regex's
// internals as maybe-uninitialized in the sanitizer build).
std::vector<std::pair<double, std::string>> PvdEntries(const std::string& xml) {
  const std::string timestep = "<DataSet timestep=\"", file = "\" file=\"";
  std::vector<std::pair<double, std::string>> entries;
  for (size_t at = xml.find(timestep); at != std::string::npos; at = xml.find(timestep, at + 1)) {
    const size_t value = at + timestep.size(), name = xml.find(file, value) + file.size();
    entries.emplace_back(std::stod(xml.substr(value, name - file.size() - value)),
                         xml.substr(name, xml.find('"', name) - name));
  }
  return entries;
}

// An RFC 4180 reader: quoted fields may hold commas, doubled quotes and line breaks.
std::vector<std::vector<std::string>> ReadCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1, std::vector<std::string>(1));
  bool quoted = false;
  for (size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    std::string& field = rows.back().back();
    if (quoted) {
      if (c == '"' && k + 1 < text.size() && text[k + 1] == '"') {
        field += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      rows.back().emplace_back();
    } else if (c == '\n') {
      rows.emplace_back(1);
    } else {
      field += c;
    }
  }
  if (rows.back().size() == 1 && rows.back()[0].empty()) rows.pop_back();
  return rows;
}

// A straight beam of `elements` along x from the origin, clamped at its start, `load` at its
// end (scene JSON), and the rest of the scene.
std::string Cantilever(const std::string& name, int elements, double EA, double EI, const std::string& formulation,
                       const std::string& load, const std::string& rest) {
  std::ostringstream json;
  json << std::setprecision(17) << R"({"beams": [{"name": )" << nlohmann::json(name).dump()
       << R"(, "start": [0, 0], "direction": [1, 0], "length": 1, "elements": )" << elements << R"(, "EA": )" << EA
       << R"(, "EI": )" << EI << R"(, "rhoA": 1, "formulation": ")" << formulation << R"("}],
      "supports": [{"type": "clamp", "beam": )"
       << nlohmann::json(name).dump() << R"(, "node": "start"}],
      "loads": [)"
       << load << "]" << rest << "}";
  return json.str();
}

StaticSummary SolveScene(const Scene& scene) {
  return SolveStatic(scene.model, scene.analysis.statics);
}

// --- CSV --------------------------------------------------------------------------------

TEST(Csv, QuotesOnlyFieldsThatNeedIt) {
  EXPECT_EQ(CsvField("plain_name 1"), "plain_name 1");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvField("cr\r"), "\"cr\r\"");
  EXPECT_EQ(CsvRow({"t", "a,b"}), "t,\"a,b\"\n");
}

TEST(Csv, NamesWithCommasAndQuotesReadBack) {
  const std::string name = "beam, \"one\"";
  const Scene scene =
      ParseScene(Cantilever(name, 4, 1e4, 1, "gerstmayr_irschik",
                            R"({"type": "force", "beam": "beam, \"one\"", "node": "end", "value": [0, -1]})",
                            R"(, "analysis": {"type": "static", "load_steps": 2},
                                               "output": {"nodes": [{"beam": "beam, \"one\"", "node": "end"}]})"));
  const StaticSummary summary = SolveScene(scene);
  const std::string dir = Folder("csv_names");
  WriteStaticResults(scene.model, scene.output, summary, ComputeResults(scene.model, scene.output.nodes, summary), dir);
  const auto shape = ReadCsv(ReadText(dir + "/shape.csv"));
  ASSERT_EQ(shape.size(), 6u);  // header and 5 nodes
  for (size_t r = 1; r < shape.size(); ++r) {
    ASSERT_EQ(shape[r].size(), 6u);
    EXPECT_EQ(shape[r][0], name);
  }
  const auto path = ReadCsv(ReadText(dir + "/load_path.csv"));
  ASSERT_EQ(path[0].size(), 8u);
  EXPECT_EQ(path[0][4], "negative_pivots");
  EXPECT_EQ(path[0][5], name + "_4_ux");
  EXPECT_EQ(path[0][7], name + "_4_rotation");

  // The dynamic header, through the same helper.
  Scene dynamic = ParseScene(Cantilever(name, 2, 1e4, 1, "gerstmayr_irschik", "",
                                        R"(, "analysis": {"type": "dynamic", "end_time": 0.01, "time_step": 0.005},
                                           "output": {"nodes": [{"beam": "beam, \"one\"", "node": 2}]})"));
  const std::string dynamic_dir = Folder("csv_names_dynamic");
  {
    DynamicRecorder recorder(dynamic.model, dynamic.output, dynamic_dir);
    Integrate(dynamic.model, dynamic.analysis.dynamic, {}, [&](const DynamicState& s) { recorder.Observe(s); });
  }
  const auto series = ReadCsv(ReadText(dynamic_dir + "/time_series.csv"));
  EXPECT_EQ(series[0].size(), 12u);
  EXPECT_EQ(series[0][10], name + "_2_ux");
  EXPECT_EQ(series.size(), 4u);  // header, t = 0, 0.005, 0.01
}

// --- VTK point data against closed forms ------------------------------------------------

// A cantilever under a tip moment M bends into a circle of curvature M/EI (the elastica,
// exactly): the interpolated shape's curvature and moment, and the tip on the circle.
TEST(SectionForces, TipMomentBendsAtConstantCurvature) {
  const double EI = 2, M = M_PI;  // kappa = pi/2: a quarter circle
  const Scene scene =
      ParseScene(Cantilever("c", 32, 1e7, EI, "gerstmayr_irschik",
                            R"({"type": "moment", "beam": "c", "node": "end", "value": 3.141592653589793})",
                            R"(, "analysis": {"type": "static", "load_steps": 4})"));
  const StaticSummary summary = SolveScene(scene);
  ASSERT_TRUE(summary.usable()) << summary.message;
  const std::string vtp = VtpFrame(scene.model, scene.model.Expand(summary.q(), 1));
  const std::vector<double> kappa = VtkArray(vtp, "curvature"), moment = VtkArray(vtp, "bending_moment");
  const std::vector<double> u = VtkArray(vtp, "displacement");
  ASSERT_EQ(kappa.size(), 32u * kVtkSamplesPerElement + 1);
  for (size_t p = 0; p < kappa.size(); ++p) {
    // The cubic's curvature departs from the circle's between nodes, at second order:
    // 3.2e-3 relative at 8 elements, 8.0e-4 at 16, 2.0e-4 at 32.
    EXPECT_NEAR(kappa[p], M / EI, 3e-4 * M / EI) << p;
    EXPECT_NEAR(moment[p], EI * kappa[p], 1e-9 * M) << p;
  }
  const double k = M / EI;
  const size_t tip = 3 * (kappa.size() - 1);
  EXPECT_NEAR(u[tip], std::sin(k) / k - 1, 1e-6);
  EXPECT_NEAR(u[tip + 1], (1 - std::cos(k)) / k, 1e-6);
}

// A bar under an axial tip force F: strain F/EA and N = F for the measure |r'| - 1
// (gerstmayr_irschik, chord_frame). With Green strain (berzeri_shabana) equilibrium reads
// EA (s^2 - 1)/2 s = F for the stretch s = |r'|, so the continuum strain s - 1 and its
// N = EA (s - 1) are not F/EA and F: the measures differ at O(strain^2), which is why the
// output says which one it shows.
TEST(SectionForces, BarUnderAxialLoadHasStrainFOverEA) {
  const double EA = 100, F = 3;
  for (const std::string formulation : {"gerstmayr_irschik", "chord_frame", "berzeri_shabana"}) {
    const Scene scene = ParseScene(Cantilever("bar", 4, EA, 1, formulation,
                                              R"({"type": "force", "beam": "bar", "node": "end", "value": [3, 0]})",
                                              R"(, "analysis": {"type": "static"})"));
    const StaticSummary summary = SolveScene(scene);
    ASSERT_TRUE(summary.usable()) << formulation << ": " << summary.message;
    const std::string vtp = VtpFrame(scene.model, scene.model.Expand(summary.q(), 1));
    double expected = F / EA;
    if (formulation == "berzeri_shabana") {
      double stretch = 1 + F / EA;  // Newton on s (s^2 - 1) / 2 = F / EA
      for (int k = 0; k < 50; ++k)
        stretch -= (stretch * (stretch * stretch - 1) / 2 - F / EA) / (1.5 * stretch * stretch - 0.5);
      expected = stretch - 1;
    }
    const std::vector<double> strain = VtkArray(vtp, "axial_strain"), N = VtkArray(vtp, "axial_force");
    const std::vector<double> kappa = VtkArray(vtp, "curvature"), direction = VtkArray(vtp, "direction");
    ASSERT_EQ(strain.size(), 17u);
    for (size_t p = 0; p < strain.size(); ++p) {
      EXPECT_NEAR(strain[p], expected, 1e-10) << formulation << " point " << p;
      EXPECT_NEAR(N[p], EA * strain[p], 1e-9) << formulation;
      EXPECT_NEAR(kappa[p], 0, 1e-9) << formulation;
      EXPECT_NEAR(direction[3 * p], 1, 1e-12) << formulation;
      EXPECT_NEAR(direction[3 * p + 1], 0, 1e-12) << formulation;
    }
    const std::vector<double> u = VtkArray(vtp, "displacement");
    EXPECT_NEAR(u[3 * 16], expected, 1e-10) << formulation;  // tip: strain times L = 1
  }
}

// Strains and curvatures are measured from the stress-free state: an unloaded arc shows
// none, a straight beam whose stress-free curvature is kappa0 shows -kappa0 and -EI kappa0.
TEST(SectionForces, MeasuredFromTheStressFreeState) {
  const Scene arc = ParseScene(R"({"beams": [{"name": "arc", "start": [0, 0], "direction": [1, 0], "radius": 1,
      "angle": 1.5, "elements": 6, "EA": 1e4, "EI": 1, "formulation": "gerstmayr_irschik"}],
      "analysis": {"type": "static"}})");
  const std::string vtp = VtpFrame(arc.model, arc.model.reference());
  for (const char* name : {"axial_strain", "curvature", "displacement"}) {
    for (const double v : VtkArray(vtp, name)) EXPECT_NEAR(v, 0, 1e-12) << name;
  }
  const Scene curved = ParseScene(R"({"beams": [{"name": "b", "start": [0, 0], "direction": [1, 0], "length": 1,
      "elements": 2, "EA": 1e4, "EI": 3, "formulation": "gerstmayr_irschik", "reference_curvature": 0.5}],
      "analysis": {"type": "static"}})");
  const std::string straight = VtpFrame(curved.model, curved.model.reference());
  for (const double v : VtkArray(straight, "curvature")) EXPECT_NEAR(v, -0.5, 1e-12);
  for (const double v : VtkArray(straight, "bending_moment")) EXPECT_NEAR(v, -1.5, 1e-12);
}

// --- series ---------------------------------------------------------------------------------

TEST(Vtk, LoadPathSeriesHasOneFramePerConvergedPoint) {
  Scene scene = ParseScene(Cantilever("c", 8, 1e5, 1, "gerstmayr_irschik",
                                      R"({"type": "force", "beam": "c", "node": "end", "value": [0, -2]})",
                                      R"(, "analysis": {"type": "static", "load_factors": [0.3, 0.7, 1]},
                                         "output": {"vtk": true, "nodes": [{"beam": "c", "node": "end"}]})"));
  const StaticSummary summary = SolveScene(scene);
  const StaticResults results = ComputeResults(scene.model, scene.output.nodes, summary);
  const std::string dir = Folder("load_path");
  WriteStaticResults(scene.model, scene.output, summary, results, dir);
  const auto entries = PvdEntries(ReadText(dir + "/load_path.pvd"));
  ASSERT_EQ(entries.size(), summary.path.size());  // the reference and every converged step
  EXPECT_GE(entries.size(), 4u);
  for (size_t k = 0; k < entries.size(); ++k) {
    EXPECT_EQ(entries[k].first, summary.path[k].load_factor);
    const std::vector<double> u = VtkArray(ReadText(dir + "/" + entries[k].second), "displacement");
    ASSERT_EQ(u.size(), 3u * 33);
    EXPECT_NEAR(u[3 * 32], results.tracked[0].displacement[k].x(), 1e-11);
    EXPECT_NEAR(u[3 * 32 + 1], results.tracked[0].displacement[k].y(), 1e-11);
    EXPECT_TRUE(VtkArray(ReadText(dir + "/" + entries[k].second), "velocity").empty());  // statics: none
  }
}

TEST(Vtk, ModeSeriesAnimatesOnePeriodAtATenthOfTheSize) {
  const Scene scene = ParseScene(R"({"beams": [{"name": "c", "start": [0, 0], "direction": [1, 0], "length": 2,
      "elements": 8, "EA": 1e4, "EI": 1, "rhoA": 1, "formulation": "gerstmayr_irschik"}],
      "supports": [{"type": "clamp", "beam": "c", "node": "start"}],
      "analysis": {"type": "modes", "modes": 2}, "output": {"vtk": true}})");
  StaticSummary summary;
  summary.status = SolveStatus::kConverged;
  summary.path.push_back({0.0, 0, 0.0, scene.model.ReferenceDofs()});
  const Modes modes = ComputeModes(scene.model, summary.q(), 0);
  const std::string dir = Folder("modes");
  WriteModeSeries(scene.model, summary, modes, 2, dir);
  for (const char* pvd : {"/mode_01.pvd", "/mode_02.pvd"}) {
    const auto entries = PvdEntries(ReadText(dir + pvd));
    ASSERT_EQ(entries.size(), static_cast<size_t>(kModeFrames)) << pvd;
    for (int j = 0; j < kModeFrames; ++j) EXPECT_EQ(entries[j].first, j / 16.0);
    // Frame 4 is the phase of sin = 1: its largest nodal displacement is 0.1 L = 0.2.
    const std::vector<double> u = VtkArray(ReadText(dir + "/" + entries[4].second), "displacement");
    double largest = 0;
    for (size_t p = 0; p < u.size() / 3; p += kVtkSamplesPerElement)
      largest = std::max(largest, std::hypot(u[3 * p], u[3 * p + 1]));
    EXPECT_NEAR(largest, 0.2, 1e-11) << pvd;
    for (const double v : VtkArray(ReadText(dir + "/" + entries[0].second), "displacement")) EXPECT_EQ(v, 0);
  }
}

// A free beam translating at (1, 0.5) and a body whose angle is driven at 2 rad/s: every
// beam point's velocity is (1, 0.5), the body's direction is (cos 2t, sin 2t), cells carry
// their beam and body indices, and the summary omits the momentum drifts, naming the drive.
TEST(Vtk, DynamicFramesCarryVelocityAndBodyOrientation) {
  const Scene scene = ParseScene(R"({"beams": [{"name": "free", "start": [0, 0], "direction": [1, 0], "length": 1,
      "elements": 2, "EA": 1e4, "EI": 1, "rhoA": 1, "formulation": "gerstmayr_irschik"}],
      "bodies": [{"name": "hub", "position": [3, 0], "mass": 1, "inertia": 1}],
      "drives": [{"body": "hub", "function": {"type": "ramp", "rate": 2}}],
      "initial": {"velocity": [1, 0.5]},
      "analysis": {"type": "dynamic", "end_time": 0.5, "time_step": 0.01, "rho_infinity": 0.8, "output_interval": 0.1},
      "output": {"vtk": true, "bodies": ["hub"], "nodes": [{"beam": "free", "node": "end"}]}})");
  const std::string dir = Folder("dynamic_vtk");
  DynamicRecorder recorder(scene.model, scene.output, dir);
  const DynamicSummary summary = Integrate(scene.model, scene.analysis.dynamic, scene.analysis.initial,
                                           [&](const DynamicState& s) { recorder.Observe(s); });
  ASSERT_TRUE(summary.usable()) << summary.message;
  recorder.Write(summary, scene.analysis.dynamic);
  const auto entries = PvdEntries(ReadText(dir + "/series.pvd"));
  ASSERT_EQ(entries.size(), recorder.rows().size());
  for (size_t k = 0; k < entries.size(); ++k) EXPECT_EQ(entries[k].first, recorder.rows()[k][0]);
  const std::string last = ReadText(dir + "/" + entries.back().second);
  const std::vector<double> velocity = VtkArray(last, "velocity"), direction = VtkArray(last, "direction");
  ASSERT_EQ(velocity.size(), 3u * 10);  // 9 beam points and the body
  for (size_t p = 0; p < 9; ++p) {
    EXPECT_NEAR(velocity[3 * p], 1, 1e-12);
    EXPECT_NEAR(velocity[3 * p + 1], 0.5, 1e-12);
  }
  EXPECT_NEAR(direction[27], std::cos(1.0), 1e-9);  // angle 2 t at t = 0.5
  EXPECT_NEAR(direction[28], std::sin(1.0), 1e-9);
  EXPECT_EQ(VtkArray(last, "beam"), (std::vector<double>{-1, 0}));  // cells: the body's vertex, the beam's line
  EXPECT_EQ(VtkArray(last, "body"), (std::vector<double>{0, -1}));

  const nlohmann::json json = nlohmann::json::parse(ReadText(dir + "/summary.json"));
  EXPECT_EQ(json["dofs"], scene.model.num_dofs());
  EXPECT_EQ(json["elements"], 2);
  EXPECT_NEAR(json["nodes"][0]["position"][0].get<double>(), 1 + 0.5, 1e-12);  // free flight: x0 + v t
  EXPECT_NEAR(json["nodes"][0]["displacement"][1].get<double>(), 0.25, 1e-12);
  EXPECT_NEAR(json["bodies"][0]["angle"].get<double>(), 1.0, 1e-9);
  EXPECT_FALSE(json.contains("linear_momentum_drift"));
  EXPECT_EQ(json["momentum_drift"], "omitted: the model has drives (drives[0])");
}

// --- dynamic summary: momentum drifts only where momentum is conserved ---------------------

TEST(DynamicSummaryFile, MomentumDriftsOnlyForAFreeSystem) {
  const char* kFree = R"({"beams": [{"name": "b", "start": [0, 0], "direction": [1, 0], "length": 1, "elements": 2,
      "EA": 1e4, "EI": 1, "rhoA": 1, "formulation": "gerstmayr_irschik"}], %s
      "initial": {"velocity": [1, 0], "angular_velocity": 1},
      "analysis": {"type": "dynamic", "end_time": 0.05, "time_step": 0.01, "integrator": "midpoint"}})";
  auto scene = [&](const std::string& items) {
    std::vector<char> text(4096);
    std::snprintf(text.data(), text.size(), kFree, items.c_str());
    return ParseScene(text.data());
  };
  auto summary_json = [&](const Scene& s, const std::string& name) {
    const std::string dir = Folder(name);
    DynamicRecorder recorder(s.model, s.output, dir);
    const DynamicSummary summary = Integrate(s.model, s.analysis.dynamic, s.analysis.initial,
                                             [&](const DynamicState& st) { recorder.Observe(st); });
    recorder.Write(summary, s.analysis.dynamic);
    return nlohmann::json::parse(ReadText(dir + "/summary.json"));
  };
  const nlohmann::json free = summary_json(scene(""), "momentum_free");
  EXPECT_LT(free["linear_momentum_drift"].get<double>(), 1e-12);
  EXPECT_LT(free["angular_momentum_drift"].get<double>(), 1e-8);
  EXPECT_FALSE(free.contains("momentum_drift"));

  const nlohmann::json couple = summary_json(
      scene(R"("loads": [{"type": "moment", "beam": "b", "node": "end", "value": 0.1}],)"), "momentum_couple");
  EXPECT_TRUE(couple.contains("linear_momentum_drift"));
  EXPECT_FALSE(couple.contains("angular_momentum_drift"));
  EXPECT_EQ(couple["momentum_drift"], "angular omitted: the model has moments (loads[0])");

  const Scene held = scene(R"("supports": [{"type": "pin", "beam": "b", "node": "start"}],
      "loads": [{"type": "gravity", "value": [0, -9.81]}],)");
  EXPECT_EQ(MomentumNotConserved(held.model, held.analysis.dynamic, false),
            "supports (supports[0]), gravity (loads[0])");
  DynamicOptions damped = held.analysis.dynamic;
  damped.damping.mass_proportional = 0.1;
  EXPECT_EQ(MomentumNotConserved(scene("").model, damped, true),
            "mass-proportional damping (analysis.damping.mass_proportional)");
}

// --- strain sanity check ------------------------------------------------------------------

// A tip load at alpha = PL^2/EI = 1e5 "converges" on 16 elements with the shape near the
// clamp crushed (|r'| far from 1): the summary warns naming the beam and element. S1 at
// alpha = 10 does not.
TEST(StrainCheck, StaticWarnsOnACrushedCantileverOnly) {
  const Scene crushed = ParseScene(Cantilever("c", 16, 1e7, 1, R"(gerstmayr_irschik", "quadrature": "lobatto_3_3)",
                                              R"({"type": "force", "beam": "c", "node": "end", "value": [0, -1e5]})",
                                              R"(, "analysis": {"type": "static", "load_steps": 100})"));
  const StaticSummary summary = SolveScene(crushed);
  EXPECT_NE(summary.warning.find(R"(beams[0] ("c") element 0 of 16)"), std::string::npos) << summary.warning;
  EXPECT_NE(summary.warning.find("axial strain"), std::string::npos);
  const std::optional<StrainExcess> excess = CheckStrains(crushed.model, crushed.model.Expand(summary.q(), 1));
  ASSERT_TRUE(excess.has_value());
  EXPECT_GT(std::abs(excess->strain), kStrainBand);

  // With a rule that locks (gauss_5_3 at EA L^2/EI = 1e5), both warnings, locking first: a
  // bar stretched to 0.3.
  const Scene both = ParseScene(Cantilever("bar", 4, 100, 1e-3, "gerstmayr_irschik",
                                           R"({"type": "force", "beam": "bar", "node": "end", "value": [30, 0]})",
                                           R"(, "analysis": {"type": "static"})"));
  const std::string warning = SolveScene(both).warning;
  EXPECT_NE(warning.find("locks: its answer"), std::string::npos) << warning;
  // The strain is uniform: which point is largest is round-off.
  EXPECT_NE(warning.find(R"(; at load factor 1: beams[0] ("bar") element )"), std::string::npos) << warning;
  EXPECT_NE(warning.find("axial strain 0.3 (|r'| = 1.3)"), std::string::npos) << warning;

  const Scene s1 = ParseScene(Cantilever("c", 16, 1e7, 1, R"(gerstmayr_irschik", "quadrature": "lobatto_3_3)",
                                         R"({"type": "force", "beam": "c", "node": "end", "value": [0, -10]})",
                                         R"(, "analysis": {"type": "static", "load_steps": 10})"));
  const StaticSummary fine = SolveScene(s1);
  ASSERT_TRUE(fine.usable());
  EXPECT_EQ(fine.warning, "");
}

// A bar yanked by a tip force of 0.3 EA overshoots its static strain 0.3: the first sample
// beyond the band is named with its time; a force of 0.01 EA leaves no warning.
TEST(StrainCheck, DynamicRecordsTheFirstSampleOutsideTheBand) {
  auto run = [](const std::string& force) {
    const Scene scene =
        ParseScene(Cantilever("bar", 4, 100, 1, "gerstmayr_irschik",
                              R"({"type": "force", "beam": "bar", "node": "end", "value": [)" + force + R"(, 0]})",
                              R"(, "analysis": {"type": "dynamic", "end_time": 1, "time_step": 0.002,
                                                  "output_interval": 0.01, "rho_infinity": 0.8})"));
    return Integrate(scene.model, scene.analysis.dynamic);
  };
  const DynamicSummary yanked = run("30");
  const size_t at = yanked.warning.find("at t = ");
  ASSERT_NE(at, std::string::npos) << yanked.warning;
  const double t = std::stod(yanked.warning.substr(at + 7));
  EXPECT_GT(t, 0);
  EXPECT_LT(t, 1);
  EXPECT_NE(yanked.warning.find(R"(beams[0] ("bar") element)"), std::string::npos);
  EXPECT_EQ(yanked.warning.find("at t = ", at + 1), std::string::npos);  // the first occurrence only
  EXPECT_EQ(run("1").warning.find("axial strain"), std::string::npos);
}

// --- the time column ----------------------------------------------------------------------

// Over 100 000 fixed steps of h = 1e-3 the sampled times are n h exactly (the step clock),
// within two ulps of k output_interval, and the run samples every 10th step.
TEST(TimeColumn, FixedStepTimesAreMultiplesOfTheStep) {
  for (const char* integrator : {"rk4", "generalized_alpha\", \"step_control\": \"fixed"}) {
    const Scene scene = ParseScene(std::string(R"({"beams": [{"name": "b", "start": [0, 0], "direction": [1, 0],
        "length": 1, "elements": 1, "EA": 10, "EI": 1, "rhoA": 1, "formulation": "gerstmayr_irschik"}],
        "initial": {"velocity": [0.1, 0]},
        "analysis": {"type": "dynamic", "end_time": 100, "time_step": 0.001, "output_interval": 0.01,
                     "integrator": ")") +
                                   integrator + R"("}})");
    std::vector<double> times;
    const DynamicSummary summary =
        Integrate(scene.model, scene.analysis.dynamic, scene.analysis.initial, [&](const DynamicState& s) {
          if (s.sampled) times.push_back(s.t);
        });
    ASSERT_TRUE(summary.usable()) << integrator << ": " << summary.message;
    ASSERT_EQ(times.size(), 10001u) << integrator;
    for (size_t k = 0; k < times.size(); ++k) {
      EXPECT_EQ(times[k], static_cast<double>(10 * k) * 0.001) << integrator << " sample " << k;
      const double target = static_cast<double>(k) * 0.01;
      EXPECT_LE(std::abs(times[k] - target), 2 * std::numeric_limits<double>::epsilon() * target) << integrator;
    }
  }
}

}  // namespace
}  // namespace ancf
