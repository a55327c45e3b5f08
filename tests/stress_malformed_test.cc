// Malformed scenes from data (tests/data/malformed_scenes.json): each case must be rejected
// with exactly the message it lists, "<JSON path>: <problem>". The cases fill what
// scene_reader_test.cc leaves out: wrong kinds of value at every level (objects, arrays,
// strings, integers out of range, vectors), the element parameters' rules as the reader
// reports them, joints, supports and loads field by field, the static and dynamic analysis
// options, bodies, drives, time functions and joints with points, dynamic outputs, and JSON
// syntax errors with their line and column.

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <ancf/input_error.h>
#include <ancf/io/scene_reader.h>

namespace ancf {
namespace {

using Json = nlohmann::json;

struct Case {
  std::string name, text, error;
};

std::string DataPath() {
  const std::string source = __FILE__;
  return source.substr(0, source.rfind('/')) + "/data/malformed_scenes.json";
}

// The base scene with the case's merge patch applied, or the case's raw text.
std::vector<Case> LoadCases() {
  std::ifstream in(DataPath());
  std::stringstream text;
  text << in.rdbuf();
  const Json data = Json::parse(text.str());  // a broken data file fails every case loudly
  std::vector<Case> cases;
  for (const Json& c : data.at("cases")) {
    Case out{c.at("name").get<std::string>(), "", c.at("error").is_string() ? c.at("error").get<std::string>() : "?"};
    if (c.contains("text")) {
      out.text = c.at("text").get<std::string>();
    } else {
      Json scene = data.at("base");
      if (c.contains("patch")) scene.merge_patch(c.at("patch"));
      if (c.contains("beam")) scene["beams"][0].merge_patch(c.at("beam"));
      out.text = scene.dump(2);
    }
    cases.push_back(out);
  }
  return cases;
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseScene(text);
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

// Every case would be vacuous if the base scene itself were rejected.
TEST(StressMalformed, BaseSceneIsValid) {
  std::ifstream in(DataPath());
  ASSERT_TRUE(in) << DataPath();
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(ErrorOf(Json::parse(text.str()).at("base").dump()), "no error");
}

// One test for all cases (a process per case costs ~0.4 s under the sanitizers); a failure
// names its case.
TEST(StressMalformed, EveryCaseRejectedWithExactMessage) {
  const std::vector<Case> cases = LoadCases();
  EXPECT_GE(cases.size(), 100u);
  for (const Case& c : cases) {
    EXPECT_EQ(ErrorOf(c.text), c.error) << "case " << c.name << ":\n" << c.text;
  }
}

}  // namespace
}  // namespace ancf
