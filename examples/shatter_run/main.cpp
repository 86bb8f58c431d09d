// SPDX-License-Identifier: MIT
// shatter_run: runs a scene file (scenes/README.md) with the example program of its case.
//
//   shatter_run SCENE.json [--out DIR] [--threads N] [any option of the case]
//   shatter_run --dump-defaults CASE      an annotated scene with every default of CASE
//   shatter_run --list                    the cases and their programs
//
// It reads the scene's "case" and replaces itself with that program (found beside shatter_run,
// or in the sibling folder of the build tree), passing --scene SCENE and every other argument:
// options given here override the scene's. The case program checks everything else in the file.
// Exit status: the case program's; 2 when the scene cannot be run at all.
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

/// The cases a scene can name: each is an example program of the same name.
constexpr std::array<std::string_view, 4> cases{"flyer_plate", "deep_target", "conoid",
                                                "taylor_bar"};

std::string case_list() {
  std::string s;
  for (auto c : cases) s += fmt::format("{}{}", s.empty() ? "" : ", ", c);
  return s;
}

void usage(std::FILE* to) {
  fmt::print(to,
             "usage: shatter_run SCENE.json [--out DIR] [--threads N] [options of the case]\n"
             "       shatter_run --dump-defaults CASE\n"
             "       shatter_run --list\n"
             "Runs a scene file (JSON, scenes/README.md) with the example program of its case\n"
             "({}); options given here override the scene's.\n",
             case_list());
}

/// The program of `name`: beside this one, or in the build tree's sibling folder.
fs::path find_program(std::string_view name, std::vector<fs::path>& tried) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path dir = ec ? fs::current_path() : self.parent_path();
  for (const fs::path& p : {dir / name, dir.parent_path() / name / name}) {
    tried.push_back(p);
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return {};
}

int exec_case(std::string_view name, const std::vector<std::string>& args) {
  std::vector<fs::path> tried;
  const fs::path program = find_program(name, tried);
  if (program.empty()) {
    std::string where;
    for (const auto& p : tried) where += "\n  " + p.string();
    fmt::print(stderr, "shatter_run: the program of case '{}' was not found; tried:{}\n", name,
               where);
    return 2;
  }
  std::vector<std::string> argv_text{program.string()};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  ::execv(program.c_str(), argv.data());
  fmt::print(stderr, "shatter_run: cannot start {}: {}\n", program.string(), std::strerror(errno));
  return 2;
}

bool known(std::string_view name) {
  for (auto c : cases)
    if (c == name) return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    usage(stderr);
    return 2;
  }
  if (args[0] == "--help" || args[0] == "-h") {
    usage(stdout);
    return 0;
  }
  if (args[0] == "--list") {
    for (auto c : cases) {
      std::vector<fs::path> tried;
      const fs::path p = find_program(c, tried);
      fmt::print("{:12} {}\n", c, p.empty() ? std::string("(not built)") : p.string());
    }
    return 0;
  }
  if (args[0] == "--dump-defaults") {
    if (args.size() != 2 || !known(args[1])) {
      fmt::print(stderr, "shatter_run: --dump-defaults takes one case: {}\n", case_list());
      return 2;
    }
    return exec_case(args[1], {"--dump-defaults"});
  }
  const std::string& scene = args[0];
  if (scene.starts_with("-")) {
    fmt::print(stderr, "shatter_run: the first argument must be a scene file, not '{}'\n", scene);
    usage(stderr);
    return 2;
  }
  std::ifstream in(scene);
  if (!in) {
    fmt::print(stderr, "shatter_run: scene '{}': cannot be read\n", scene);
    return 2;
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in, nullptr, true, true);
  } catch (const nlohmann::json::parse_error& e) {
    fmt::print(stderr, "shatter_run: scene '{}': is not valid JSON: {}\n", scene, e.what());
    return 2;
  }
  if (!j.is_object() || !j.contains("case") || !j["case"].is_string()) {
    fmt::print(stderr, "shatter_run: scene '{}': case: missing or not a text; expected one of {}\n",
               scene, case_list());
    return 2;
  }
  const std::string name = j["case"].get<std::string>();
  if (!known(name)) {
    fmt::print(stderr, "shatter_run: scene '{}': case: \"{}\" is not a case; expected one of {}\n",
               scene, name, case_list());
    return 2;
  }
  std::vector<std::string> rest{"--scene", scene};
  rest.insert(rest.end(), args.begin() + 1, args.end());
  return exec_case(name, rest);
}
