// cantilever_tip_load: the elastica benchmark S1 with the ancf library, from C++.
//
// A cantilever of length L = 1, clamped at x = 0, bending stiffness EI = 1 and axial
// stiffness EA = 1e7 (nearly inextensible), carries a dead (non-rotating) force P = 3
// downwards at its free end: alpha = P L^2 / EI = 3, a large deflection. The beam is meshed
// into 16 planar ANCF elements of the "gerstmayr_irschik" formulation and the static
// equilibrium is followed from zero load to the full load in 10 load steps with Newton's
// method. The program prints the solver's status and the tip displacement (current position
// minus reference position).
//
// The same problem as a scene file is cantilever_tip_load.json (`ancf run
// cantilever_tip_load.json -o out` writes the tip's displacement to out/summary.json).
//
// Build against an installed ancf (README.md):
//   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/ancf/prefix
//   cmake --build build
//   ./build/cantilever_tip_load
//
// Exit status: 0 converged, 1 the solve did not converge, 2 invalid input.

#include <cstdio>

#include <ancf/ancf.h>

int main() {
  try {
    // 1. The beam: L = 1 along x from the origin, 16 elements, EA = 1e7, EI = 1.
    ancf::ModelBuilder builder;
    ancf::BeamSpec beam;
    beam.name = "cantilever";
    beam.start = {0, 0};
    beam.direction = {1, 0};
    beam.length = 1;
    beam.elements = 16;
    beam.section.EA = 1e7;
    beam.section.EI = 1;
    beam.section.formulation = "gerstmayr_irschik";
    const int b = builder.AddBeam(beam);

    // 2. The support: clamped at its start (position and slope direction fixed).
    ancf::SupportSpec clamp;
    clamp.type = ancf::SupportSpec::Type::kClamp;
    clamp.node = builder.Start(b);
    builder.AddSupport(clamp);

    // 3. The load: a dead force (0, -3) at the tip, alpha = P L^2 / EI = 3.
    ancf::LoadSpec tip_force;
    tip_force.type = ancf::LoadSpec::Type::kForce;
    tip_force.node = builder.End(b);
    tip_force.value = {0, -3};
    builder.AddLoad(tip_force);

    // 4. The discrete model (supports eliminated from the coordinates).
    const ancf::Model model = builder.Build();

    // 5. Solve: Newton (the default) along 10 uniform load steps.
    ancf::StaticOptions options;
    options.load_steps = 10;
    const ancf::StaticSummary summary = ancf::SolveStatic(model, options);
    std::printf("%s\n", summary.BriefReport().c_str());

    // 6. The tip displacement: current position minus reference, at the last converged point.
    const Eigen::VectorXd x = model.Expand(summary.q(), summary.load_factor);
    const int v = model.RawIndex(builder.End(b), ancf::kX);
    const double ux = x(v) - model.reference()(v);
    const double uy = x(v + 1) - model.reference()(v + 1);
    std::printf("status: %s\n", ancf::StatusName(summary.status));
    std::printf("tip displacement: %.17g %.17g\n", ux, uy);

    return summary.usable() ? 0 : 1;
  } catch (const ancf::InputError& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 2;
  }
}
