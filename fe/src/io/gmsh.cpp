// Gmsh 4.1 ASCII reader (https://gmsh.info/doc/texinfo/gmsh.html#MSH-file-format). The file is read as a
// stream of whitespace-separated tokens that remember their line, so that every error names file:line.

#include "wavestrike/fe/io/gmsh.hpp"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "wavestrike/common/case_file.hpp"

namespace wavestrike::fe {

using common::CaseError;

namespace {

struct Token {
  std::string text;
  int line;
};

class Tokens {
 public:
  explicit Tokens(const std::string& path) : path_(path) {
    std::ifstream in(path);
    if (!in) throw CaseError(path, 0, "", "cannot open the mesh file");
    std::string s;
    int line = 0;
    while (std::getline(in, s)) {
      ++line;
      std::size_t i = 0;
      while (i < s.size()) {
        if (std::isspace(static_cast<unsigned char>(s[i]))) {
          ++i;
          continue;
        }
        std::size_t j = i;
        if (s[i] == '"') {  // physical names are quoted and may hold spaces
          j = s.find('"', i + 1);
          if (j == std::string::npos) fail(line, "unterminated quoted name");
          tokens_.push_back({s.substr(i + 1, j - i - 1), line});
          i = j + 1;
          continue;
        }
        while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
        tokens_.push_back({s.substr(i, j - i), line});
        i = j;
      }
    }
    last_line_ = line;
  }

  [[noreturn]] void fail(int line, const std::string& problem) const { throw CaseError(path_, line, "", problem); }
  bool done() const { return pos_ >= tokens_.size(); }
  int line() const { return done() ? last_line_ : tokens_[pos_].line; }
  const Token& next(const std::string& what) {
    if (done()) fail(last_line_, "unexpected end of the file while reading " + what + " (truncated?)");
    return tokens_[pos_++];
  }
  long long integer(const std::string& what) {
    const Token& t = next(what);
    std::size_t used = 0;
    long long v = 0;
    try {
      v = std::stoll(t.text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.text.size() || t.text.empty())
      fail(t.line, "expected an integer (" + what + "), found '" + t.text + "'");
    return v;
  }
  long long count(const std::string& what) {
    const int l = line();
    const long long v = integer(what);
    if (v < 0) fail(l, "negative " + what);
    return v;
  }
  double real(const std::string& what) {
    const Token& t = next(what);
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(t.text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.text.size() || t.text.empty() || !std::isfinite(v))
      fail(t.line, "expected a number (" + what + "), found '" + t.text + "'");
    return v;
  }
  void expect(const std::string& word) {
    const Token& t = next(word);
    if (t.text != word) fail(t.line, "expected " + word + ", found '" + t.text + "' (bad count?)");
  }
  /// Skips the rest of the line of the token just read (elements of types this reader does not know).
  void skip_line(int line) {
    while (!done() && tokens_[pos_].line == line) ++pos_;
  }

 private:
  std::string path_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  int last_line_ = 0;
};

}  // namespace

ElementMesh read_gmsh(const std::string& path, const std::string& physical, GmshElements want,
                      const std::string& asked_by) {
  Tokens in(path);
  const std::string asked = asked_by.empty() ? "" : " (asked for by " + asked_by + ")";
  std::map<std::string, std::pair<int, int>> names;  // name -> (dim, physical tag)
  std::map<std::pair<int, int>, std::vector<int>> entity_physicals;  // (dim, entity tag) -> physical tags
  std::map<long long, Point3> nodes;
  struct Element {
    int type, line, dim, entity;
    std::vector<long long> nodes;
  };
  std::vector<Element> elements;
  std::set<std::string> seen;

  bool first = true;
  while (!in.done()) {
    const Token head = in.next("a section");
    if (head.text.empty() || head.text[0] != '$' || head.text.rfind("$End", 0) == 0)
      in.fail(head.line, "expected a section ($Name), found '" + head.text + "'");
    const std::string name = head.text.substr(1);
    if (first && name != "MeshFormat") in.fail(head.line, "the file must start with $MeshFormat (not a Gmsh mesh?)");
    first = false;
    if (!seen.insert(name).second) in.fail(head.line, "section $" + name + " appears twice");
    if (name == "MeshFormat") {
      const Token version = in.next("the format version");
      const long long file_type = in.integer("the file type");
      in.integer("the data size");
      // 4.0 numbers its node blocks differently from 4.1 and 2.x has no entities: only 4.1 is read
      if (version.text.rfind("4.", 0) != 0 || version.text == "4" || version.text.rfind("4.0", 0) == 0)
        in.fail(version.line, "format version " + version.text +
                                  " (only 4.1 ASCII is read; export with Mesh.MshFileVersion = 4.1)");
      if (file_type != 0) in.fail(version.line, "a binary file (only 4.1 ASCII is read; export without Mesh.Binary)");
    } else if (name == "PhysicalNames") {
      const long long n = in.count("the number of physical names");
      for (long long i = 0; i < n; ++i) {
        const int dim = static_cast<int>(in.integer("a physical dimension"));
        const int tag = static_cast<int>(in.integer("a physical tag"));
        const Token& nm = in.next("a physical name");
        if (nm.text.rfind("$End", 0) == 0) in.fail(nm.line, "fewer physical names than the count says");
        names[nm.text] = {dim, tag};
      }
    } else if (name == "Entities") {
      long long n[4];
      for (auto& c : n) c = in.count("the number of entities");
      for (int dim = 0; dim < 4; ++dim)
        for (long long i = 0; i < n[dim]; ++i) {
          const int tag = static_cast<int>(in.integer("an entity tag"));
          for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) in.real("an entity bounding box");
          const long long np = in.count("the number of physical tags");
          auto& list = entity_physicals[{dim, tag}];
          for (long long k = 0; k < np; ++k) list.push_back(static_cast<int>(in.integer("a physical tag")));
          if (dim > 0) {
            const long long nb = in.count("the number of bounding entities");
            for (long long k = 0; k < nb; ++k) in.integer("a bounding entity tag");
          }
        }
    } else if (name == "Nodes") {
      const long long blocks = in.count("the number of node blocks");
      const int count_line = in.line();
      const long long total = in.count("the number of nodes");
      in.integer("the minimum node tag");
      in.integer("the maximum node tag");
      long long read = 0;
      for (long long b = 0; b < blocks; ++b) {
        const int dim = static_cast<int>(in.integer("a node block's entity dimension"));
        in.integer("a node block's entity tag");
        const long long parametric = in.integer("a node block's parametric flag");
        const long long nb = in.count("the number of nodes in a block");
        std::vector<std::pair<long long, int>> tags;
        for (long long k = 0; k < nb; ++k) {
          const int l = in.line();
          tags.push_back({in.integer("a node tag"), l});
        }
        for (const auto& [tag, l] : tags) {
          Point3 p;
          for (auto& c : p) c = in.real("a node coordinate");
          if (parametric)
            for (int k = 0; k < dim; ++k) in.real("a node's parametric coordinate");
          if (!nodes.emplace(tag, p).second) in.fail(l, "node tag " + std::to_string(tag) + " defined twice");
        }
        read += nb;
      }
      if (read != total)
        in.fail(count_line, "the header says " + std::to_string(total) + " nodes, the blocks hold " +
                                std::to_string(read));
    } else if (name == "Elements") {
      const long long blocks = in.count("the number of element blocks");
      const int count_line = in.line();
      const long long total = in.count("the number of elements");
      in.integer("the minimum element tag");
      in.integer("the maximum element tag");
      long long read = 0;
      for (long long b = 0; b < blocks; ++b) {
        const int dim = static_cast<int>(in.integer("an element block's entity dimension"));
        const int entity = static_cast<int>(in.integer("an element block's entity tag"));
        const int type = static_cast<int>(in.integer("an element type"));
        const long long nb = in.count("the number of elements in a block");
        const int per = type == 1 ? 2 : (type == 3 ? 4 : -1);
        for (long long k = 0; k < nb; ++k) {
          Element e{type, in.line(), dim, entity, {}};
          in.integer("an element tag");
          if (per < 0) {
            in.skip_line(e.line);  // one element per line, as Gmsh writes them
          } else {
            for (int j = 0; j < per; ++j) e.nodes.push_back(in.integer("an element's node tag"));
          }
          elements.push_back(std::move(e));
        }
        read += nb;
      }
      if (read != total)
        in.fail(count_line, "the header says " + std::to_string(total) + " elements, the blocks hold " +
                                std::to_string(read));
    } else {
      // a section this reader does not use ($NodeData, $Periodic, ...)
      while (true) {
        const Token& t = in.next("section $" + name);
        if (t.text == "$End" + name) break;
      }
      continue;
    }
    in.expect("$End" + name);
  }
  for (const char* s : {"MeshFormat", "PhysicalNames", "Entities", "Nodes", "Elements"})
    if (!seen.count(s)) in.fail(in.line(), std::string("no $") + s + " section" +
                                               (std::string(s) == "PhysicalNames" ? " (the file has no named physical groups)" : ""));

  auto it = names.find(physical);
  if (it == names.end()) {
    std::string list;
    for (const auto& [n, dt] : names) list += (list.empty() ? "" : ", ") + n;
    in.fail(0, "no physical group named '" + physical + "' (defined: " + (list.empty() ? "none" : list) + ")" + asked);
  }
  const auto [pdim, ptag] = it->second;
  const int want_dim = want == GmshElements::quads ? 2 : 1;
  if (pdim != want_dim)
    in.fail(0, "physical group '" + physical + "' has dimension " + std::to_string(pdim) + "; this part needs " +
                   (want_dim == 2 ? "a surface of quads (dimension 2)" : "a curve of lines (dimension 1)") + asked);

  ElementMesh mesh;
  mesh.source = std::filesystem::weakly_canonical(std::filesystem::absolute(path)).string();
  std::map<long long, int> index;  // tag -> index in mesh.nodes
  std::vector<const Element*> chosen;
  for (const auto& e : elements) {
    if (e.dim != pdim) continue;
    auto ep = entity_physicals.find({e.dim, e.entity});
    if (ep == entity_physicals.end())
      in.fail(e.line, "element block on entity " + std::to_string(e.entity) + " (dimension " + std::to_string(e.dim) +
                          ") not in $Entities");
    bool in_group = false;
    for (int t : ep->second) in_group = in_group || t == ptag;
    if (!in_group) continue;
    if (e.type != (want == GmshElements::quads ? 3 : 1))
      in.fail(e.line, "element of type " + std::to_string(e.type) + " in physical group '" + physical +
                          "' (this part takes only " + (want == GmshElements::quads ? "4-node quads, type 3" : "2-node lines, type 1") +
                          ")");
    for (long long t : e.nodes)
      if (!nodes.count(t)) in.fail(e.line, "node tag " + std::to_string(t) + " is not defined in $Nodes");
    chosen.push_back(&e);
    for (long long t : e.nodes) index[t] = 0;
  }
  if (chosen.empty()) in.fail(0, "physical group '" + physical + "' has no elements" + asked);
  for (auto& [tag, i] : index) {
    i = static_cast<int>(mesh.nodes.size());
    mesh.nodes.push_back(nodes[tag]);
    mesh.tags.push_back(tag);
  }
  for (const Element* e : chosen) {
    if (want == GmshElements::quads)
      mesh.quads.push_back({index[e->nodes[0]], index[e->nodes[1]], index[e->nodes[2]], index[e->nodes[3]]});
    else
      mesh.lines.push_back({index[e->nodes[0]], index[e->nodes[1]]});
  }
  return mesh;
}

}  // namespace wavestrike::fe
