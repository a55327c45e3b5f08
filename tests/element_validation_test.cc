// Bad element parameters are InputErrors whose message names the field, the rule and the value.

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include <ancf/element/beam_element.h>
#include <ancf/input_error.h>

#include "test_support.h"

namespace ancf {
namespace {

std::string ErrorOf(const ElementParameters& p) {
  try {
    BeamElement::Create(p, "beams[2]");
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

ElementParameters Good() {
  return testing::Parameters("gerstmayr_irschik", "", 1.0, 1e4, 2.0);
}

TEST(ElementValidation, NamesFieldProblemAndValue) {
  ElementParameters p = Good();
  p.length = 0;
  EXPECT_EQ(ErrorOf(p), "beams[2].length: must be > 0, got 0");
  p = Good();
  p.length = -2.5;
  EXPECT_EQ(ErrorOf(p), "beams[2].length: must be > 0, got -2.5");
  p = Good();
  p.EA = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ErrorOf(p), "beams[2].EA: must be finite, got nan");
  p = Good();
  p.EI = -1;
  EXPECT_EQ(ErrorOf(p), "beams[2].EI: must be >= 0, got -1");
  p = Good();
  p.rhoA = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ErrorOf(p), "beams[2].rhoA: must be finite, got inf");
  p = Good();
  p.formulation = "timoshenko";
  EXPECT_EQ(ErrorOf(p),
            "beams[2].formulation: unknown formulation \"timoshenko\"; known: chord_frame, "
            "gerstmayr_irschik, berzeri_shabana");
  p = Good();
  p.quadrature = "gauss_7_7";
  EXPECT_EQ(ErrorOf(p),
            "beams[2].quadrature: formulation \"gerstmayr_irschik\" has no rule \"gauss_7_7\"; "
            "known: gauss_5_3, gauss_4_2, lobatto_3_3");
  p = Good();
  p.formulation = "chord_frame";
  p.reference_curvature = 0.5;
  EXPECT_EQ(ErrorOf(p),
            "beams[2].reference_curvature: formulation \"chord_frame\" has a straight, "
            "unstrained reference only; got 0.5");
}

// An empty quadrature selects the formulation's default rule, recorded in the parameters.
TEST(ElementValidation, DefaultRuleIsRecorded) {
  EXPECT_EQ(BeamElement::Create(Good()).parameters().quadrature, "gauss_5_3");
  ElementParameters p = Good();
  p.formulation = "chord_frame";
  EXPECT_EQ(BeamElement::Create(p).parameters().quadrature, "exact");
}

}  // namespace
}  // namespace ancf
