// Shared by the magcone-cli end-to-end tests: running the real binary in a per-test temp
// folder and reading what it printed.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace magcone::test {

namespace fs = std::filesystem;

struct Result {
  int status = -1;  // exit code; -1 if the process did not exit normally
  std::string out;
  std::string err;
};

inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream is(s);
  while (std::getline(is, cell, sep)) cells.push_back(cell);
  if (!s.empty() && s.back() == sep && sep == ',') cells.emplace_back();
  return cells;
}

inline std::string describe(const Result& r) {
  return "status " + std::to_string(r.status) + "\nstdout:\n" + r.out + "\nstderr:\n" + r.err;
}

// A fresh folder per test, removed afterwards; cli() runs magcone-cli inside the test.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("magcone-cli-" + std::string(info->test_suite_name()) + "-" + info->name() + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  // Runs magcone-cli with args (and an optional environment prefix such as "VAR=x"); its
  // standard input is stdin_pipe_from's content through a pipe when given, else empty.
  Result cli(const std::vector<std::string>& args, const std::string& env = "",
             const std::string& stdin_pipe_from = "") const {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    std::string cmd = stdin_pipe_from.empty() ? "" : "cat " + quote(stdin_pipe_from) + " | ";
    cmd += env.empty() ? "" : env + " ";
    cmd += quote(MAGCONE_CLI_PATH);
    for (const auto& a : args) cmd += " " + quote(a);
    cmd += std::string(stdin_pipe_from.empty() ? " </dev/null" : "") + " >" + quote(out.string()) + " 2>" + quote(err.string());
    const int rc = std::system(cmd.c_str());
    Result r;
    r.status = (rc != -1 && WIFEXITED(rc)) ? WEXITSTATUS(rc) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return path(name);
  }

  fs::path dir_;
};

}  // namespace magcone::test
