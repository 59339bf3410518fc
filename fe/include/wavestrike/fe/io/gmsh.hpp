#pragma once
// Gmsh .msh reader (format 4.1, ASCII): the elements of one physical group as an ElementMesh. Only what the
// FE parts need is interpreted: $MeshFormat, $PhysicalNames, $Entities (entity -> physical tags), $Nodes and
// $Elements (type 1 = 2-node line, type 3 = 4-node quad); other sections are skipped.

#include <string>

#include "wavestrike/fe/case_spec.hpp"

namespace wavestrike::fe {

enum class GmshElements { quads, lines };

/// The elements of physical group `physical` (which must be of kind `want`; elements of other types in the
/// group are an error, elements of other groups are ignored) and the nodes they use, sorted by node tag.
/// Errors are common::CaseError naming the .msh file and its line; `asked_by` ("case.yaml:12") is added to
/// the messages that concern the request rather than the file.
ElementMesh read_gmsh(const std::string& path, const std::string& physical, GmshElements want,
                      const std::string& asked_by);

}  // namespace wavestrike::fe
