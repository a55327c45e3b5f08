#pragma once

#include <ancf/element/beam_element.h>
#include <ancf/model/model_spec.h>

namespace ancf {

// The parameters of element k of `beam`, meshed as `mesh`: its section and length and, for a
// curved beam, its reference shape (the nodes' positions and unit tangents).
ElementParameters ElementOf(const BeamSpec& beam, const BeamMesh& mesh, int k);

}  // namespace ancf
