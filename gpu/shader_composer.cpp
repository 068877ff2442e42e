#include "gpu/shader_composer.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace ctvdb::gpu {
namespace {

bool hasUnits(const std::string& dir) { return std::ifstream(dir + "/raycast_main.frag.glsl").good(); }

// The executable's folder, or empty.
std::string executableDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return {};
  std::string exe(buf, static_cast<std::size_t>(n));
  const auto slash = exe.rfind('/');
  return slash == std::string::npos ? std::string() : exe.substr(0, slash);
}

// Unit N's line L is line N * kLinesPerUnit + L of the program: the line of a message names the
// unit even where the compiler reports source string 0 (Mesa does for some errors).
constexpr int kLinesPerUnit = 10000;

std::string lineDirective(int line, int unit) {
  return "#line " + std::to_string(unit * kLinesPerUnit + line) + " " + std::to_string(unit) + "\n";
}

// A unit's declarations (hook "") or one of its sections: lines from firstLine of the file.
struct Block {
  std::string hook;
  int firstLine = 1;
  std::vector<std::string> lines;
};

struct ParsedUnit {
  std::string file;
  int number = 0;  // its GLSL source-string number
  bool fillsHooks = true;
  std::vector<Block> blocks;  // blocks[0]: the declarations
};

// "#pragma ctvdb KIND NAME": true with kind and name set; a malformed one throws.
bool ctvdbPragma(const std::string& line, const std::string& file, int lineNo, std::string* kind, std::string* name) {
  std::istringstream in(line);
  std::string hash, ctvdb, rest;
  if (!(in >> hash >> ctvdb) || hash != "#pragma" || ctvdb != "ctvdb") return false;
  if (!(in >> *kind >> *name) || (*kind != "hook" && *kind != "section") || (in >> rest && rest.rfind("//", 0) != 0))
    throw std::runtime_error("shader unit " + file + ":" + std::to_string(lineNo) +
                             ": expected `#pragma ctvdb hook NAME` or `#pragma ctvdb section NAME`");
  return true;
}

ParsedUnit parseUnit(const ShaderUnitUse& use, int number) {
  ParsedUnit u{use.file, number, use.fillsHooks, {Block{}}};
  std::istringstream text(readShaderUnit(use.file));
  std::string line, kind, name;
  for (int lineNo = 1; std::getline(text, line); ++lineNo) {
    if (lineNo >= kLinesPerUnit) throw std::runtime_error("shader unit " + use.file + " is too long");
    if (ctvdbPragma(line, use.file, lineNo, &kind, &name) && kind == "section") {
      u.blocks.push_back(Block{name, lineNo + 1, {}});
      continue;
    }
    u.blocks.back().lines.push_back(line);
  }
  for (auto& b : u.blocks)  // the blank lines before the next section
    while (!b.lines.empty() && b.lines.back().find_first_not_of(" \t") == std::string::npos) b.lines.pop_back();
  return u;
}

class Composer {
 public:
  explicit Composer(std::vector<ParsedUnit> units) : units_(std::move(units)) {}

  void emitUnit(const ParsedUnit& u) {
    out_ += "// unit: " + u.file + "\n";
    emitBlock(u, u.blocks[0], "", 0);
  }

  // Every section of a unit that fills hooks must have found its placeholder.
  void checkPlaced() const {
    for (const auto& u : units_)
      for (std::size_t i = 1; u.fillsHooks && i < u.blocks.size(); ++i)
        if (!placed_.count(u.blocks[i].hook))
          throw std::runtime_error("shader unit " + u.file + ": section " + u.blocks[i].hook + " fills no hook of this shader");
  }

  std::string& out() { return out_; }

 private:
  void emitBlock(const ParsedUnit& u, const Block& b, const std::string& indent, int depth) {
    if (depth > 8) throw std::runtime_error("shader unit " + u.file + ": hooks nested too deep (a section filling its own hook?)");
    out_ += lineDirective(b.firstLine, u.number);
    std::string kind, name;
    for (std::size_t i = 0; i < b.lines.size(); ++i) {
      const std::string& line = b.lines[i];
      const int lineNo = b.firstLine + static_cast<int>(i);
      if (!ctvdbPragma(line, u.file, lineNo, &kind, &name)) {
        out_ += (line.empty() ? std::string() : indent + line) + "\n";
        continue;
      }
      if (placed_[name]++)
        throw std::runtime_error("shader unit " + u.file + ":" + std::to_string(lineNo) + ": hook " + name + " is placed twice");
      const std::string inner = indent + line.substr(0, line.find_first_not_of(" \t"));
      for (const auto& v : units_)
        for (std::size_t s = 1; v.fillsHooks && s < v.blocks.size(); ++s)
          if (v.blocks[s].hook == name) {
            out_ += inner + "// " + v.file + ": section " + name + "\n";
            emitBlock(v, v.blocks[s], inner, depth + 1);
          }
      out_ += lineDirective(lineNo + 1, u.number);
    }
  }

  std::vector<ParsedUnit> units_;
  std::map<std::string, int> placed_;
  std::string out_;
};

}  // namespace

std::string ShaderRecipe::key() const {
  // The folder the units come from: a program composed from another CTVDB_SHADERS is another
  // program (bench render --compare-shaders switches between two in one process).
  const char* folder = std::getenv("CTVDB_SHADERS");
  std::string k = std::string("F:") + (folder ? folder : "") + ';';
  for (const auto& d : defines) k += "D:" + d + ';';
  for (const auto& u : units) k += (u.fillsHooks ? "U:" : "L:") + u.file + ';';
  for (const auto& s : samplers) k += "S:" + s + ';';
  return k;
}

int ShaderRecipe::textureUnit(const std::string& sampler) const {
  for (std::size_t i = 0; i < samplers.size(); ++i)
    if (samplers[i] == sampler) return static_cast<int>(i);
  return -1;
}

std::string shaderDirectory() {
  if (const char* env = std::getenv("CTVDB_SHADERS"); env && *env) {
    if (!hasUnits(env)) throw std::runtime_error(std::string("CTVDB_SHADERS=") + env + " holds no shader units");
    return env;
  }
  // Beside the executable: ../share/ctvdb/shaders where `cmake --install` puts them, or ../shaders.
  if (const std::string exe = executableDir(); !exe.empty())
    for (const std::string& beside : {exe + "/../share/ctvdb/shaders", exe + "/../shaders"})
      if (hasUnits(beside)) return beside;
#ifdef CTVDB_SHADER_DIR
  if (hasUnits(CTVDB_SHADER_DIR)) return CTVDB_SHADER_DIR;
#endif
  throw std::runtime_error("no shader folder found: set CTVDB_SHADERS to ctvdb's shaders/");
}

std::string readShaderUnit(const std::string& name) {
  // Read afresh each time (only a program not yet in the cache is composed), so an edited unit
  // takes effect with the next new program.
  const std::string path = shaderDirectory() + "/" + name;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read shader unit " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

ComposedShader composeShader(const ShaderRecipe& recipe) {
  // The #version line comes first, from its own unit; then the scene's defines; then its units.
  ComposedShader shader;
  shader.sourceNames.push_back("(version and defines)");
  std::vector<ParsedUnit> units;
  for (const auto& use : recipe.units) {
    units.push_back(parseUnit(use, static_cast<int>(shader.sourceNames.size())));
    shader.sourceNames.push_back(use.file);
  }
  Composer composer(units);
  std::string& src = composer.out();
  src = readShaderUnit("version.glsl");
  if (!src.empty() && src.back() != '\n') src += '\n';
  for (const auto& d : recipe.defines) src += "#define " + d + "\n";
  for (const auto& u : units) composer.emitUnit(u);
  composer.checkPlaced();
  shader.source = std::move(src);
  return shader;
}

std::string nameUnitsInLog(const std::string& log, const std::vector<std::string>& sourceNames) {
  static const std::regex mesa(R"(^(\d+):(\d+)\((\d+)\))"), nvidia(R"(^(\d+)\((\d+)\))");
  std::istringstream in(log);
  std::string line, out;
  // "unit:line" from a message's source string and (program) line.
  const auto where = [&](const std::string& source, const std::string& programLine) {
    const long long l = std::stoll(programLine);
    const std::size_t unit = l >= kLinesPerUnit ? static_cast<std::size_t>(l / kLinesPerUnit) : std::stoul(source);
    if (unit >= sourceNames.size()) return source + ":" + programLine;
    return sourceNames[unit] + ":" + std::to_string(l % kLinesPerUnit);
  };
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, mesa)) line = where(m[1], m[2]) + "(" + m[3].str() + ")" + m.suffix().str();
    else if (std::regex_search(line, m, nvidia)) line = where(m[1], m[2]) + m.suffix().str();
    out += line + "\n";
  }
  return out;
}

}  // namespace ctvdb::gpu
