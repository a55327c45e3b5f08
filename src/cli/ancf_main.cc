// ancf: command-line front end of the planar ANCF toolkit.
//
//   ancf demo     prints the mass matrix of one element and, for every generated
//                 formulation, the strain energy, internal force and tangent stiffness of
//                 the same strongly deformed element
//   ancf --help   this text
//
// Bad input prints "error: <path>: <problem>" and exits with status 2.

#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include <Eigen/Core>

#include "common/input_error.h"
#include "element/beam_element.h"

namespace {

constexpr const char* kUsage =
    "usage: ancf <command>\n"
    "\n"
    "commands:\n"
    "  demo     mass matrix and energy / force / stiffness of a deformed element,\n"
    "           for every formulation\n"
    "  --help   this text\n";

// A fixed, strongly deformed element: rigid placement at 0.3 rad, stretched ~3 %,
// end slopes turned by about +-0.25 rad.
ancf::Vector8 DeformedState(double l) {
  ancf::Vector8 e = ancf::RigidPlacement(0.1, -0.2, 0.3, l);
  ancf::Vector8 delta;
  delta << 0.0, 0.0, -0.05, 0.22, 0.015, 0.004, 0.07, -0.25;
  return e + delta;
}

int Demo() {
  ancf::ElementParameters p;
  p.length = 0.5;
  p.EA = 1.0e4;
  p.EI = 10.0;
  p.rhoA = 2.0;
  const Eigen::IOFormat fmt(6, 0, "  ", "\n", "    ", "");
  const ancf::BeamElement reference = ancf::BeamElement::Create(p);
  std::cout << "Element: l = " << p.length << ", EA = " << p.EA << ", EI = " << p.EI
            << ", rhoA = " << p.rhoA << "\n\nMass matrix M (Eq. 8):\n"
            << reference.MassMatrix().format(fmt) << "\n";
  const ancf::Vector8 e = DeformedState(p.length);
  std::cout << "\nDeformed state e:\n" << e.transpose().format(fmt) << "\n";
  for (const auto& [formulation, rule] : ancf::AvailableFormulations()) {
    p.formulation = formulation;
    p.quadrature = rule;
    const ancf::BeamElement element = ancf::BeamElement::Create(p);
    ancf::Vector8 force;
    ancf::Matrix8 stiffness;
    const double U = element.EnergyForceStiffness(e, &force, &stiffness);
    std::cout << "\n" << formulation << " (" << rule << "): " << element.kernels().title
              << "\n  strain energy U = " << U << "\n  internal force dU/de:\n"
              << force.transpose().format(fmt) << "\n  tangent stiffness d2U/de2:\n"
              << stiffness.format(fmt) << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  try {
    const std::string command = argv[1];
    if (command == "demo") return Demo();
    std::fprintf(stderr, "error: unknown command \"%s\"\n\n%s", argv[1], kUsage);
    return 2;
  } catch (const ancf::InputError& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 2;
  }
}
