#include "rearrange/geometry/mesh_loader.hpp"

#include <assimp/DefaultIOSystem.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <new>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "rearrange/core/decimal.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/core/text_encoding.hpp"
#include "rearrange/core/xml_bounds.hpp"

#include <tinyxml.h>

namespace rearrange::geometry {

namespace {

void appendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                const Eigen::Vector3d& scale, TriangleMesh& out) {
  const aiMatrix4x4 X = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int offset = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = X * mesh.mVertices[v];
      out.vertices.emplace_back(scale.x() * p.x, scale.y() * p.y, scale.z() * p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      out.triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                 offset + static_cast<int>(face.mIndices[1]),
                                 offset + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    appendNode(scene, *node.mChildren[c], X, scale, out);
}

namespace {

/// assimp's file access with the checks of every input (core/file_io.hpp): the files a mesh
/// names (an OBJ's mtllib, a glTF's buffers) are opened only if they are regular files within the
/// size bound, so a FIFO among them cannot hang the loader. A file refused is one assimp cannot
/// open: it goes on without it (an OBJ without its materials) or says so.
class CheckedIOSystem : public Assimp::DefaultIOSystem {
 public:
  bool Exists(const char* file) const override { return readable(file); }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (!readable(file)) return nullptr;
    Assimp::IOStream* stream = Assimp::DefaultIOSystem::Open(file, mode);
    if (stream) opened.push_back(std::filesystem::absolute(file).lexically_normal().string());
    return stream;
  }
  /// Every file assimp read: the mesh file, an OBJ's materials, ... (TriangleMesh::files).
  std::vector<std::string> opened;

 private:
  static bool readable(const char* file) {
    try {
      checkInputFile(file);
      return true;
    } catch (const Error&) {
      return false;
    }
  }
};

}  // namespace

/// The most vertices a polygon of a PLY face list may have: assimp's reader allocates the count
/// each face states.
constexpr double kMaxPolygonVertices = 1000;
/// The largest `offset` of a COLLADA primitive's input: one per input, and a file has a handful.
constexpr int kMaxColladaInputOffset = 32;
/// The most `<instance_geometry>` elements a COLLADA file may hold: assimp's reader copies the
/// geometry for each before any count of the result can be made (5 000 instances of a
/// 9 800-triangle grid, a 374 KB file, took 16 s and 2.35 GB), and a collision mesh needs a few.
constexpr std::size_t kMaxColladaInstances = 1'000;
/// The most lines a PLY header may have (a mesh's has about ten): assimp's reader takes time
/// quadratic in the header's elements (200 000 took 26 s).
constexpr int kMaxPlyHeaderLines = 1000;

/// The next line of a PLY file as assimp's reader takes it (IOStreamBuffer::getNextLine): it ends
/// at CR, LF, NUL or FF, and one that starts at such a character first skips past the next LF.
/// Lines split at LF alone had 200 000 CR-separated elements on one line, which assimp read.
bool plyLine(std::istream& in, std::string& line, int& end) {
  const auto isLineEnd = [](int c) { return c == '\r' || c == '\n' || c == '\0' || c == '\f'; };
  line.clear();
  int c = in.get();
  if (isLineEnd(c))
    while (c != '\n' && c != EOF) c = in.get();
  if (c == '\n') c = in.get();
  if (c == EOF) return false;
  for (; c != EOF && !isLineEnd(c); c = in.get()) line += static_cast<char>(c);
  end = c;
  return true;
}

/// Holds a PLY file to the mesh bounds before assimp reads it, since its reader allocates what the
/// file declares: the element counts of the header (`element vertex 4000000000` ran out of
/// memory; any element may hold at most as many rows as the file has bytes) and the length of
/// every list (a face of 0x20000000 vertices took 4 GB and 17 s), with the list's count read as
/// assimp reads it (a signed char of 0xff is -1, which it takes as 2^32 - 1). The rows are walked
/// as the header lays them out, a line each in ASCII; a file that ends early is left to assimp to
/// report.
void checkPlyCounts(const std::string& path) {
  const auto fail = [&](const std::string& why) {
    throw Error(ErrorKind::MissingMesh, path, "cannot load the mesh: " + why);
  };
  /// A scalar type of the format: its size in bytes, and how its bytes read.
  struct Type {
    int size = 0;  ///< 0: not a PLY type
    bool isSigned = false, isFloat = false;
  };
  struct Property {
    bool list = false;
    Type count, value;
  };
  struct Element {
    std::string name;
    double count = 0;
    std::vector<Property> properties;
  };
  const auto typeOf = [](const std::string& name) {
    static const std::map<std::string, Type> types = {
        {"char", {1, true, false}},    {"int8", {1, true, false}},    {"uchar", {1, false, false}},
        {"uint8", {1, false, false}},  {"short", {2, true, false}},   {"int16", {2, true, false}},
        {"ushort", {2, false, false}}, {"uint16", {2, false, false}}, {"int", {4, true, false}},
        {"int32", {4, true, false}},   {"uint", {4, false, false}},   {"uint32", {4, false, false}},
        {"float", {4, true, true}},    {"float32", {4, true, true}},  {"double", {8, true, true}},
        {"float64", {8, true, true}}};
    const auto it = types.find(name);
    return it == types.end() ? Type{} : it->second;
  };
  std::error_code ec;
  const double fileBytes = static_cast<double>(std::filesystem::file_size(path, ec));
  std::ifstream in(path, std::ios::binary);
  std::string line, format;
  std::vector<Element> elements;
  // The header is text of a few lines, even in a binary file.
  bool ended = false;
  int end = 0;
  for (int lines = 0; lines < kMaxPlyHeaderLines && plyLine(in, line, end); ++lines) {
    // assimp ends the header at the token alone, after blanks (TokenMatch): `end_headerX` does
    // not end it, and the check read no further while assimp went on to a later element line.
    const std::size_t token = line.find_first_not_of(" \t");
    if (token != std::string::npos && line.compare(token, 10, "end_header") == 0 &&
        (line.size() == token + 10 || line[token + 10] == ' ' || line[token + 10] == '\t')) {
      ended = true;
      // Binary rows start after the line's LF (a CR LF's too).
      if (format != "ascii" && end != '\n' && end != EOF)
        in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
      break;
    }
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "format") {
      // assimp takes the first format line and skips later ones: the check took the last and
      // walked the rows in another encoding than assimp's.
      if (format.empty()) words >> format;
    } else if (keyword == "element") {
      Element e;
      if (!(words >> e.name >> e.count) || e.count < 0) return;  // assimp reports it
      // Any other element is read row by row as well (30 million rows of one took 10 s).
      const double bound = e.name == "vertex" ? 3.0 * kMaxMeshTriangles
                           : e.name == "face" ? static_cast<double>(kMaxMeshTriangles)
                                              : std::min(fileBytes, 3.0 * kMaxMeshTriangles);
      if (!(e.count <= bound))
        fail("its header declares " + line.substr(line.find(e.name)) + ", more than the " +
             std::to_string(static_cast<std::uint64_t>(bound)) +
             (e.name == "vertex" || e.name == "face"
                  ? " a mesh of at most " + std::to_string(kMaxMeshTriangles) + " triangles holds"
                  : " rows another element may have (as many as a mesh's vertices, and at "
                    "most a row per byte of the file's " +
                        std::to_string(static_cast<std::uint64_t>(fileBytes)) + ")"));
      elements.push_back(e);
    } else if (keyword == "property" && !elements.empty()) {
      std::string type, countType, valueType;
      words >> type;
      Property property;
      property.list = type == "list";
      if (property.list) {
        words >> countType >> valueType;
        property.count = typeOf(countType);
        property.value = typeOf(valueType);
      } else {
        property.value = typeOf(type);
      }
      if (property.value.size == 0 || (property.list && property.count.size == 0))
        return;  // a type assimp reports
      elements.back().properties.push_back(property);
    }
  }
  // assimp's reader looks for end_header without end: a file without one hung the process.
  if (!ended)
    fail("its header has no end_header line within its first " +
         std::to_string(kMaxPlyHeaderLines) + " lines, more than a PLY header may have");
  const bool ascii = format == "ascii";
  const bool little = format == "binary_little_endian";
  if (!ascii && !little && format != "binary_big_endian") return;
  // assimp's reader steps over a line end where the binary rows begin: with a first byte of LF
  // (a vertex at x = -0.02 in floats) it read every value one byte late, a valid file aborted in
  // triangulation, and shifted list lengths passed the bound below.
  if (!ascii && in.peek() == '\n')
    fail("its binary rows begin with the byte 0x0a, which the PLY reader takes for the header's "
         "line end and then reads every value one byte late; write the mesh as ASCII PLY or in "
         "another format");
  // A list length as assimp takes it: a negative count is converted to unsigned.
  const auto listLength = [&](double length, const Element& e, double row) {
    if (length < 0) length += 4294967296.0;
    if (!(length <= kMaxPolygonVertices))
      fail(e.name + " " + std::to_string(static_cast<std::uint64_t>(row)) + " lists " +
           (std::isfinite(length) && length < 1e18
                ? std::to_string(static_cast<std::uint64_t>(length))
                : std::string("too many")) +
           " values, more than the " + std::to_string(static_cast<int>(kMaxPolygonVertices)) +
           " a polygon may have");
    return static_cast<std::size_t>(length);
  };
  // A binary scalar of `type` at the stream's position, as a double.
  const auto readScalar = [&](const Type& type, double& value) {
    unsigned char bytes[8] = {};
    if (!in.read(reinterpret_cast<char*>(bytes), type.size)) return false;
    if (!little) std::reverse(bytes, bytes + type.size);
    if (type.isFloat) {
      if (type.size == 4) {
        float f = 0;
        std::memcpy(&f, bytes, 4);
        value = f;
      } else {
        std::memcpy(&value, bytes, 8);
      }
      return true;
    }
    std::uint64_t u = 0;
    for (int b = 0; b < type.size; ++b) u |= static_cast<std::uint64_t>(bytes[b]) << (8 * b);
    const int bits = 8 * type.size;
    value = type.isSigned && (u >> (bits - 1)) ? static_cast<double>(u) - std::ldexp(1.0, bits)
                                               : static_cast<double>(u);
    return true;
  };
  for (const Element& e : elements) {
    bool hasList = false;
    std::size_t rowBytes = 0;
    for (const Property& p : e.properties) {
      hasList = hasList || p.list;
      rowBytes += static_cast<std::size_t>(p.value.size);
    }
    if (!ascii && !hasList) {
      in.seekg(static_cast<std::streamoff>(e.count) * static_cast<std::streamoff>(rowBytes),
               std::ios::cur);
      continue;
    }
    for (double row = 0; row < e.count; ++row) {
      if (ascii) {
        if (!plyLine(in, line, end)) return;
        std::istringstream tokens(line);
        for (const Property& p : e.properties) {
          double value = 0;
          if (!(tokens >> value)) break;  // assimp reports a short row
          if (!p.list) continue;
          const std::size_t n = listLength(value, e, row);
          std::size_t k = 0;
          while (k < n && tokens >> value) ++k;
        }
      } else {
        for (const Property& p : e.properties) {
          if (!p.list) {
            in.seekg(p.value.size, std::ios::cur);
            continue;
          }
          double length = 0;
          if (!readScalar(p.count, length)) return;
          const std::size_t n = listLength(length, e, row);
          in.seekg(static_cast<std::streamoff>(n) * p.value.size, std::ios::cur);
        }
        if (!in) return;
      }
    }
  }
}

/// The most objects (`o` lines) an OBJ file may declare, and the most groups (`g` lines):
/// assimp's reader makes a mesh per object and takes longer than linear time in their count
/// (200 000 one-triangle objects, 3.6 MB, ran past 60 s; 20 000 took 4 s); 200 000 groups took
/// 2.5 s and 680 MB.
constexpr std::size_t kMaxObjObjects = 10'000;
/// The most vertices one OBJ face (`f` line, with its `\` continuations) may have, as a PLY
/// row's list is bounded: assimp triangulates a polygon in quadratic time (one face of 200 000
/// vertices, within kMaxMeshTriangles, ran past 60 s; 40 000 took 6.4 s).
constexpr std::size_t kMaxObjFaceVertices = 1'000;

/// True when `word` is a number as mesh files write them and assimp's readers take them: decimal,
/// starting with a digit or a sign, with an optional point and exponent. Its number reader stops
/// at the first other character and keeps what it read (`0x1p-5` was 0), and its OBJ reader
/// counts a vertex's numbers by their first character (`.02` was none).
bool isMeshNumber(const std::string& word) {
  if (word.empty() || word.find_first_not_of("0123456789+-.eE") != std::string::npos ||
      word[0] == '.' || word[0] == 'e' || word[0] == 'E')
    return false;
  char* stop = nullptr;
  std::strtod(word.c_str(), &stop);
  return stop == word.c_str() + word.size();
}

/// Holds an OBJ file to kMaxObjObjects and kMaxObjFaceVertices, its lines split as assimp's
/// reader splits them (at CR, LF, NUL or FF; a `\` before the end continues the line), and
/// every vertex (`v` line) to 3, 4 or 6 numbers (a position, with w or a colour): `v 0 0` took a
/// coordinate from the next line.
void checkObjCounts(const std::string& text, const std::string& path) {
  const auto lineEnd = [](char c) { return c == '\n' || c == '\r' || c == '\0' || c == '\f'; };
  const auto blank = [](char c) { return c == ' ' || c == '\t'; };
  std::size_t objects = 0, groups = 0, line = 1, faceLine = 0, faceVertices = 0;
  bool lineStart = true, inFace = false, inToken = false, continued = false;
  const auto refuse = [&](std::size_t at, const std::string& what) {
    throw Error(ErrorKind::MissingMesh, path,
                "cannot load the mesh: line " + std::to_string(at) + ": " + what);
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (lineEnd(c)) {
      line += c == '\n' ? 1 : 0;
      // A CR LF after the `\` is one line end.
      continued = inFace && i > 0 && (text[i - 1] == '\\' || (continued && lineEnd(text[i - 1])));
      inFace = continued;
      inToken = false;
      lineStart = !inFace;
      continue;
    }
    if (inFace) {
      if (blank(c) || c == '\\') {
        inToken = false;
      } else if (!inToken) {
        inToken = true;
        if (++faceVertices > kMaxObjFaceVertices)
          refuse(faceLine, "a face of more than " + std::to_string(kMaxObjFaceVertices) +
                               " vertices; split it into smaller faces");
      }
      continue;
    }
    if (!lineStart || blank(c)) continue;
    lineStart = false;
    if (i + 1 >= text.size() || !blank(text[i + 1])) continue;
    if (c == 'o' && ++objects > kMaxObjObjects)
      refuse(line, "more than " + std::to_string(kMaxObjObjects) +
                       " objects ('o' lines); merge them into fewer");
    if (c == 'g' && ++groups > kMaxObjObjects)
      refuse(line, "more than " + std::to_string(kMaxObjObjects) +
                       " groups ('g' lines); merge them into fewer");
    if (c == 'v') {
      std::size_t end = i + 1;
      while (end < text.size() && !lineEnd(text[end])) ++end;
      if (text[end - 1] == '\\') continue;  // continued: its numbers are on the next line too
      std::istringstream words(text.substr(i + 2, end - i - 2));
      std::size_t numbers = 0;
      for (std::string word; words >> word; ++numbers)
        if (!isMeshNumber(word))
          refuse(line, "a vertex coordinate '" + printable(word) +
                           "', which is not a decimal number that starts with a digit or a sign");
      if (numbers != 3 && numbers != 4 && numbers != 6)
        refuse(line, "a vertex of " + std::to_string(numbers) +
                         " numbers; a 'v' line holds x y z, with w or r g b after them");
      i = end - 1;
      continue;
    }
    if (c == 'f') {
      inFace = true;
      faceLine = line;
      faceVertices = 0;
      ++i;  // past the blank after 'f'
    }
  }
}

/// Holds an ASCII STL file (one that assimp's reader takes for ASCII: it starts with `solid`
/// and is not sized as a binary file of its header's facet count) to its grammar where assimp's
/// reader is lenient: every facet's loop has 3 vertices of 3 numbers (a fourth vertex was
/// dropped without a word), and every solid ends with `endsolid` (a file cut short loaded what
/// it held).
void checkAsciiStl(const std::string& text, const std::string& path) {
  if (text.size() >= 84) {
    std::uint32_t facets = 0;
    std::memcpy(&facets, text.data() + 80, 4);
    if (84 + 50.0 * facets == static_cast<double>(text.size())) return;  // binary
  }
  const std::size_t start = text.find_first_not_of(" \t\r\n\f\v");
  if (start == std::string::npos || text.compare(start, 5, "solid") != 0) return;
  // assimp's test of the text: a byte beyond ASCII in the first 500 is a binary file's.
  if (text.size() >= 500 && std::any_of(text.begin() + static_cast<std::ptrdiff_t>(start),
                                        text.begin() + static_cast<std::ptrdiff_t>(start) + 500,
                                        [](char c) { return static_cast<unsigned char>(c) > 127; }))
    return;
  const auto refuse = [&](std::size_t line, const std::string& what) {
    throw Error(ErrorKind::MissingMesh, path,
                "cannot load the mesh: line " + std::to_string(line) + ": " + what);
  };
  std::size_t line = 1, loopLine = 0, vertices = 0;
  bool inSolid = false, inLoop = false;
  for (std::size_t i = 0; i < text.size();) {
    if (std::isspace(static_cast<unsigned char>(text[i]))) {
      line += text[i++] == '\n' ? 1 : 0;
      continue;
    }
    std::size_t end = i;
    while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end]))) ++end;
    const std::string word = text.substr(i, end - i);
    i = end;
    if (word == "solid" || word == "endsolid") {
      inSolid = word == "solid";
      while (i < text.size() && text[i] != '\n' && text[i] != '\r') ++i;  // the solid's name
    } else if (word == "loop") {
      inLoop = true;
      loopLine = line;
      vertices = 0;
    } else if (word == "vertex") {
      ++vertices;
      for (int k = 0; k < 3; ++k) {
        while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
        end = i;
        while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end]))) ++end;
        if (!isMeshNumber(text.substr(i, end - i)))
          refuse(line, "a vertex of fewer than 3 numbers, or one that is not a decimal number");
        i = end;
      }
    } else if (word == "endloop") {
      if (vertices != 3)
        refuse(loopLine, "a facet of " + std::to_string(vertices) +
                             " vertices; an STL facet is a triangle of 3");
      inLoop = false;
    }
  }
  if (inSolid || inLoop)
    refuse(line, "the file ends inside a " + std::string(inLoop ? "facet" : "solid") +
                     ", before its 'endsolid' line (cut short?)");
}

/// A COLLADA file may not instance nodes by reference (`<instance_node>`): assimp's reader follows
/// them without looking for cycles (a node that instances itself crashed the process) or counting
/// what they multiply (24 nodes each instancing the next twice are 2^24 copies: 2.9 GB).
void checkNoInstancedNodes(const std::string& text, const std::string& path) {
  const std::size_t at = text.find("<instance_node");
  if (at != std::string::npos)
    throw Error(ErrorKind::MissingMesh, path,
                "cannot load the mesh: it instances a node by reference (<instance_node>, line " +
                    std::to_string(lineAt(text, at)) +
                    "), which is not read: such references may form cycles or multiply without "
                    "bound; export the mesh without node instances");
}

/// A COLLADA file's numbers as assimp's reader indexes by them, checked before it reads them: it
/// sizes an array by its `count` and reads an accessor's values at offset + i * stride without
/// comparing either with the values there, so `<float_array count="0">` over 12 values, an
/// accessor's stride or offset of 10^9 and skin weights beyond their source crashed the process,
/// and `count="11"` over 12 loaded a coordinate from past the array. Checked: every array's
/// `count` is the number of its values; every accessor names an array of the file and stays
/// within it (offset + count x stride values, stride at least 1 and at least its params); a
/// primitive's `count` is within kMaxMeshTriangles and an input's `offset` small; controllers
/// (skins, morphs), which a collision mesh does not need, are refused. Text that does not parse
/// is assimp's to report.
void checkColladaData(const std::string& text, const std::string& path) {
  TiXmlDocument document;
  document.Parse(text.c_str());
  if (document.Error() || !document.RootElement()) return;
  const auto refuse = [&](const TiXmlElement* e, const std::string& why) {
    throw Error(ErrorKind::MissingMesh, path,
                "cannot load the mesh: line " + std::to_string(e->Row()) + ": <" + e->ValueStr() +
                    "> " + why);
  };
  // A count as the file writes it: digits only; nullopt when absent.
  const auto number = [&](const TiXmlElement* e, const char* name) -> std::optional<double> {
    const char* value = e->Attribute(name);
    if (!value) return std::nullopt;
    const std::string digits(value);
    if (digits.empty() || digits.size() > 15 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      refuse(e, std::string("has ") + name + " '" + printable(digits) +
                    "', which is not a count (digits, at most 15)");
    return std::stod(digits);
  };
  std::vector<const TiXmlElement*> elements;
  for (std::vector<const TiXmlElement*> open{document.RootElement()}; !open.empty();) {
    const TiXmlElement* e = open.back();
    open.pop_back();
    elements.push_back(e);
    for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
      open.push_back(c);
  }
  // An id names one element: assimp resolves a reference to the last of a name, this check
  // would to the first (an array of 12 values checked, one of 11 read).
  std::map<std::string, const TiXmlElement*> ids;
  for (const TiXmlElement* e : elements) {
    const char* id = e->Attribute("id");
    if (!id) continue;
    const auto [it, first] = ids.emplace(id, e);
    if (first) continue;
    const auto [before, after] = std::minmax(
        it->second, e, [](const auto* a, const auto* b) { return a->Row() < b->Row(); });
    refuse(after, "has the id '" + printable(id) + "' of the <" + before->ValueStr() +
                      "> of line " + std::to_string(before->Row()) + "; an id names one element");
  }
  std::map<std::string, double> arrayValues;  // the float arrays' values, by id
  for (const TiXmlElement* e : elements) {
    const std::string& name = e->ValueStr();
    if (name == "controller") refuse(e, "(a skin or morph) is not read: a collision mesh is its geometry; export the mesh without controllers");
    if (name.size() < 6 || name.compare(name.size() - 6, 6, "_array") != 0) continue;
    double values = 0;
    std::istringstream words(e->GetText() ? e->GetText() : "");
    for (std::string word; words >> word; ++values)
      // assimp's number reader reads "0x1p-5" as 0 and stops there.
      if (name == "float_array" && !isMeshNumber(word) &&
          !(word[0] == '.' && isMeshNumber("0" + word)))
        refuse(e, "holds '" + printable(word) + "', which is not a decimal number");
    const std::optional<double> count = number(e, "count");
    if (!count || *count != values)
      refuse(e, "declares count " + (count ? std::to_string(static_cast<std::uint64_t>(*count)) : std::string("none")) +
                    " and holds " + std::to_string(static_cast<std::uint64_t>(values)) + " values");
    // A geometry's coordinates are floats: assimp keeps a Name_array's or an IDREF_array's
    // words as text and then read their numbers, which it never made (a crash).
    if (const char* id = e->Attribute("id"); id && name == "float_array") arrayValues[id] = values;
  }
  // The primitives (triangles, polygons, strips) each geometry declares, by id: its instances
  // together are the mesh assimp makes.
  const auto isPrimitive = [](const std::string& name) {
    return name == "triangles" || name == "polylist" || name == "polygons" || name == "trifans" ||
           name == "tristrips" || name == "lines" || name == "linestrips";
  };
  std::map<std::string, double> geometryPrimitives;
  for (const TiXmlElement* g : elements) {
    const char* id = g->Attribute("id");
    if (g->ValueStr() != "geometry" || !id) continue;
    double primitives = 0;
    for (std::vector<const TiXmlElement*> open{g}; !open.empty();) {
      const TiXmlElement* e = open.back();
      open.pop_back();
      if (isPrimitive(e->ValueStr())) primitives += number(e, "count").value_or(0);
      for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
        open.push_back(c);
    }
    geometryPrimitives[id] = primitives;
  }
  std::size_t instances = 0;
  double instancedPrimitives = 0;
  for (const TiXmlElement* e : elements) {
    const std::string& name = e->ValueStr();
    if (name == "instance_geometry") {
      const char* url = e->Attribute("url");
      const auto geometry =
          url && url[0] == '#' ? geometryPrimitives.find(url + 1) : geometryPrimitives.end();
      instancedPrimitives += geometry == geometryPrimitives.end() ? 0 : geometry->second;
      if (instancedPrimitives > static_cast<double>(kMaxMeshTriangles))
        refuse(e, "makes the instances hold more than the " + std::to_string(kMaxMeshTriangles) +
                      " triangles a mesh may hold (each instance is a copy of its geometry)");
      if (++instances > kMaxColladaInstances)
        refuse(e, "makes " + std::to_string(instances) + " geometry instances, more than the " +
                      std::to_string(kMaxColladaInstances) +
                      " a mesh file may hold (each is a copy of its geometry)");
    } else if (name == "accessor") {
      const char* source = e->Attribute("source");
      const auto array = source && source[0] == '#' ? arrayValues.find(source + 1) : arrayValues.end();
      if (array == arrayValues.end())
        refuse(e, "names the source '" + printable(source ? source : "") +
                      "', which is no <float_array> of the file");
      const double count = number(e, "count").value_or(0);
      const double offset = number(e, "offset").value_or(0);
      const double stride = number(e, "stride").value_or(1);
      double params = 0;
      for (const TiXmlElement* c = e->FirstChildElement("param"); c; c = c->NextSiblingElement("param")) ++params;
      if (stride < 1 || stride < params)
        refuse(e, "has stride " + std::to_string(static_cast<std::uint64_t>(stride)) + " for " +
                      std::to_string(static_cast<std::uint64_t>(params)) + " params");
      if (count > 0 && offset + count * stride > array->second)
        refuse(e, "reads " + std::to_string(static_cast<std::uint64_t>(offset + count * stride)) +
                      " values (offset + count x stride) of an array of " +
                      std::to_string(static_cast<std::uint64_t>(array->second)));
    } else if (name == "p" || name == "vcount") {
      // assimp reads an index of "-5" as 4294967291 and a vertex count of "-1" alike; 2^32
      // wraps; a polygon of no vertices (a count of 0, an empty <p>) aborts its triangulation.
      std::istringstream words(e->GetText() ? e->GetText() : "");
      std::size_t count = 0;
      for (std::string word; words >> word; ++count)
        if (word.size() > 9 || word.find_first_not_of("0123456789") != std::string::npos ||
            (name == "vcount" && std::stoul(word) == 0))
          refuse(e, "holds '" + printable(word) + "', which is not " +
                        (name == "p" ? "an index (digits, below 10^9)"
                                     : "a polygon's vertex count (1 to 999999999)"));
      if (count == 0) refuse(e, "is empty: a primitive of no vertex");
    } else if (name == "input") {
      if (number(e, "offset").value_or(0) > kMaxColladaInputOffset)
        refuse(e, "has offset " + printable(e->Attribute("offset")) + ", more than the " +
                      std::to_string(kMaxColladaInputOffset) + " a primitive's inputs need");
    } else if (isPrimitive(name)) {
      if (number(e, "count").value_or(0) > static_cast<double>(kMaxMeshTriangles))
        refuse(e, "has count " + printable(e->Attribute("count")) + ", more than the " +
                      std::to_string(kMaxMeshTriangles) + " triangles a mesh may hold");
    }
  }
}

/// The formats a mesh may be in, by the file's extension: those whose reader neither recurses
/// per level of the file nor trusts its indices, or (COLLADA) whose XML is first held to the XML
/// bounds. assimp picks its reader by the extension, so a file of another format is never parsed.
/// Its other readers recurse on what a file nests (glTF's JSON, its node tree, DirectX frames,
/// COLLADA nodes): 200 000 nested arrays in a .gltf crashed the process.
bool isXmlMeshFormat(const std::string& extension) { return extension == ".dae"; }
void checkMeshFormat(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".obj" && extension != ".stl" && extension != ".ply" &&
      !isXmlMeshFormat(extension))
    throw Error(ErrorKind::MissingMesh, path,
                "cannot load the mesh: " +
                    (extension.empty() ? std::string("the file name has no extension")
                                       : "'" + extension + "' files are not read") +
                    "; a mesh is an OBJ (.obj), STL (.stl), PLY (.ply) or COLLADA (.dae) file");
  if (extension == ".ply") checkPlyCounts(path);
  if (extension == ".stl") checkAsciiStl(readTextFile(path), path);
  if (extension == ".obj") {
    const std::string text = readTextFile(path);
    // assimp read a UTF-16 OBJ as one of no triangle.
    if (const std::string problem = wideEncodingProblem(text, "an OBJ file"); !problem.empty())
      throw Error(ErrorKind::MissingMesh, path, "cannot load the mesh: " + problem);
    checkObjCounts(text, path);
  }
  if (isXmlMeshFormat(extension)) {
    const std::string text = readTextFile(path);
    try {
      checkXmlBounds(text, path, "a mesh file");
    } catch (const Error& e) {
      throw Error(ErrorKind::MissingMesh, path, e.reason());
    }
    checkNoInstancedNodes(text, path);
    checkColladaData(text, path);
  }
}

/// Checks what the reader made before anything reads it by index: every node's meshes exist, the
/// nodes nest at most kMaxXmlDepth deep (appendNode() recurses on them), and every face names
/// vertices of its mesh (the PLY reader passed a face of vertex 1000000 of 3 on, and the
/// post-processing read beyond the vertices: a crash).
void checkParsedMesh(const aiScene& scene, const std::string& path) {
  const auto fail = [&](const std::string& why) {
    throw Error(ErrorKind::MissingMesh, path, "cannot load the mesh: " + why);
  };
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    if (!mesh || (mesh->mNumVertices > 0 && !mesh->mVertices) ||
        (mesh->mNumFaces > 0 && !mesh->mFaces))
      fail("mesh " + std::to_string(m) + " is incomplete");
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      // The triangulation asserts on a face of no vertex (a PLY list of count 0): an abort.
      if (face.mNumIndices == 0)
        fail("face " + std::to_string(f) + " of mesh " + std::to_string(m) + " has no vertex");
      if (face.mNumIndices > 0 && !face.mIndices)
        fail("face " + std::to_string(f) + " of mesh " + std::to_string(m) + " is incomplete");
      for (unsigned i = 0; i < face.mNumIndices; ++i)
        if (face.mIndices[i] >= mesh->mNumVertices)
          fail("face " + std::to_string(f) + " of mesh " + std::to_string(m) + " names vertex " +
               std::to_string(face.mIndices[i]) + ", of " + std::to_string(mesh->mNumVertices) +
               " (the indices count from 0)");
    }
  }
  std::vector<std::pair<const aiNode*, int>> nodes = {{scene.mRootNode, 1}};
  while (!nodes.empty()) {
    const auto [node, depth] = nodes.back();
    nodes.pop_back();
    if (depth > kMaxXmlDepth)
      fail("its nodes nest more than " + std::to_string(kMaxXmlDepth) + " deep");
    for (unsigned m = 0; m < node->mNumMeshes; ++m)
      if (node->mMeshes[m] >= scene.mNumMeshes)
        fail("a node names mesh " + std::to_string(node->mMeshes[m]) + ", of " +
             std::to_string(scene.mNumMeshes));
    for (unsigned c = 0; c < node->mNumChildren; ++c) {
      if (!node->mChildren[c]) fail("a node's child is missing");
      nodes.emplace_back(node->mChildren[c], depth + 1);
    }
  }
}

std::shared_ptr<const TriangleMesh> readMesh(const std::string& path,
                                             const Eigen::Vector3d& scale) {
  try {
    checkInputFile(path);  // assimp opens the file itself: a FIFO must not reach it
  } catch (const Error& e) {
    throw Error(ErrorKind::MissingMesh, path, e.reason());
  }
  checkMeshFormat(path);
  Assimp::Importer importer;
  auto* files = new CheckedIOSystem;
  importer.SetIOHandler(files);  // the importer owns it
  const aiScene* scene = nullptr;
  const auto read = [&](const auto& step) {
    try {
      scene = step();
    } catch (const std::bad_alloc&) {  // said "std::bad_alloc" (a PLY list beyond memory)
      throw Error(ErrorKind::MissingMesh, path,
                  "cannot load the mesh: reading it takes more memory than there is");
    } catch (const std::length_error&) {  // said "vector::reserve" (an empty PLY tristrip)
      throw Error(ErrorKind::MissingMesh, path,
                  "cannot load the mesh: the reader met a list it cannot hold (a count of 0?)");
    }
    if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
      // assimp says nothing of some failures (a COLLADA <instance_geometry> of no geometry).
      const std::string why = importer.GetErrorString();
      throw Error(ErrorKind::MissingMesh, path,
                  "cannot load the mesh: " +
                      (why.empty() ? std::string("the reader made no complete scene of it") : why));
    }
  };
  read([&] { return importer.ReadFile(path, 0); });
  checkParsedMesh(*scene, path);
  // Counted on the parsed polygons (an n-gon is n - 2 triangles), before the post-processing
  // steps that cost the most.
  std::size_t triangles = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    for (unsigned f = 0; f < scene->mMeshes[m]->mNumFaces; ++f)
      triangles += std::max(scene->mMeshes[m]->mFaces[f].mNumIndices, 2u) - 2;
  if (triangles > kMaxMeshTriangles)
    throw Error(ErrorKind::MissingMesh, path,
                "the mesh holds " + std::to_string(triangles) + " triangles, more than the " +
                    std::to_string(kMaxMeshTriangles) + " a mesh may hold");
  // Keep vertices where they are (no pre-transform): node transforms are applied by appendNode.
  read([&] {
    return importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                        aiProcess_SortByPType);
  });
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->source = path;
  mesh->files = files->opened;
  appendNode(*scene, *scene->mRootNode, aiMatrix4x4(), scale, *mesh);
  if (mesh->triangles.empty())
    throw Error(ErrorKind::MissingMesh, path, "the file holds no triangle");
  for (const Eigen::Vector3d& v : mesh->vertices)
    if (!(v.cwiseAbs().maxCoeff() <= kMaxShapeLength)) {
      std::ostringstream why;
      why << "a vertex at (" << v.x() << ", " << v.y() << ", " << v.z()
          << ") m, scale applied, is out of range: each coordinate must lie within +-"
          << kMaxShapeLength << " m";
      // assimp reads coordinates in single precision: a finite 1e300 in the file arrives as inf.
      if (!v.allFinite()) why << " (a value beyond single precision, 3.4e38, reads as infinite)";
      throw Error(ErrorKind::MissingMesh, path, why.str());
    }
  // A mesh is a shape as a box is, within kMinShapeLength: a URDF scale of 1e-6 shrank one to
  // micrometres, smaller than any scene shape may be. Its largest extent is held to it (a flat
  // mesh has no depth).
  Eigen::Vector3d low = mesh->vertices.front(), high = low;
  for (const Eigen::Vector3d& v : mesh->vertices) {
    low = low.cwiseMin(v);
    high = high.cwiseMax(v);
  }
  if (const double extent = (high - low).maxCoeff(); !(extent >= kMinShapeLength))
    throw Error(ErrorKind::MissingMesh, path,
                "the mesh, scale applied, spans " + decimalText(extent) +
                    " m at most, less than the " + decimalText(kMinShapeLength) +
                    " m a shape must span");
  // Triangles that are all degenerate (collinear, `f 1 1 1`) bound nothing: such an obstacle was
  // used. Asked once the vertices are known to be finite.
  const auto hasArea = [&](const Eigen::Vector3i& t) {
    const Eigen::Vector3d& a = mesh->vertices[static_cast<std::size_t>(t[0])];
    return (mesh->vertices[static_cast<std::size_t>(t[1])] - a)
               .cross(mesh->vertices[static_cast<std::size_t>(t[2])] - a)
               .squaredNorm() > 0.0;
  };
  if (std::none_of(mesh->triangles.begin(), mesh->triangles.end(), hasArea))
    throw Error(ErrorKind::MissingMesh, path, "the file holds no triangle of area > 0");
  mesh->closed = isClosed(*mesh);
  return mesh;
}

}  // namespace

void checkMeshScale(const Eigen::Vector3d& scale, const std::string& source) {
  for (int i = 0; i < 3; ++i)
    if (!(scale[i] >= kMinMeshScale && scale[i] <= kMaxMeshScale))
      throw Error(ErrorKind::InvalidArgument, source,
                  std::string("scale factor ") + "xyz"[i] + ": " +
                      outOfRange(scale[i], kMinMeshScale, kMaxMeshScale));
}

void TriangleTally::add(const TriangleMesh& mesh) {
  triangles_ += mesh.triangles.size();
  if (triangles_ > limit_)
    throw Error(ErrorKind::MissingMesh, mesh.source,
                "with this mesh the " + model_ + "'s meshes hold " + std::to_string(triangles_) +
                    " triangles, more than the " + std::to_string(limit_) + " a " +
                    model_ + " may hold");
}

std::shared_ptr<const TriangleMesh> loadMesh(const std::string& path,
                                             const Eigen::Vector3d& scale) {
  checkMeshScale(scale, path);
  std::error_code ec;
  std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
  const std::string key = ec ? path : canonical.string();

  static std::mutex mutex;
  static std::map<std::tuple<std::string, double, double, double>,
                  std::shared_ptr<const TriangleMesh>>
      cache;
  const auto cacheKey = std::make_tuple(key, scale.x(), scale.y(), scale.z());
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(cacheKey); it != cache.end()) return it->second;
  }
  auto mesh = readMesh(path, scale);
  std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(cacheKey, std::move(mesh)).first->second;
}

}  // namespace rearrange::geometry
