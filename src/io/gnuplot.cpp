// Running gnuplot (see gnuplot.hpp): finding it, spawning it on a script, reporting its
// failures, its work directories, and the quoting and number formats of its scripts.
#include "gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <locale>
#include <sstream>
#include <system_error>

#include "saltus/io/plot.hpp"

extern char** environ;

namespace saltus::detail {

namespace fs = std::filesystem;

namespace {

constexpr const char* kGnuplotMissing =
    "gnuplot not found: install it with `apt-get install gnuplot-nox`";

std::string system_message(int err) {
  return std::error_code(err, std::generic_category()).message();
}

bool is_executable_file(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

std::atomic<unsigned long> work_counter{0};

}  // namespace

// ---------------------------------------------------------------------------
// The executable and its runs
// ---------------------------------------------------------------------------

fs::path find_gnuplot(const fs::path& configured) {
  const std::string name = configured.string();
  if (name.empty()) throw PlotError(kGnuplotMissing);
  if (name.find('/') != std::string::npos) {
    if (is_executable_file(configured)) return configured;
    throw PlotError(std::string(kGnuplotMissing) + " (no executable '" + name + "')");
  }
  // The directories of PATH in turn; an empty one is the current directory.
  const char* path_env = std::getenv("PATH");
  const std::string path = path_env ? path_env : "/usr/local/bin:/usr/bin:/bin";
  std::size_t begin = 0;
  while (begin <= path.size()) {
    std::size_t end = path.find(':', begin);
    if (end == std::string::npos) end = path.size();
    const std::string dir = path.substr(begin, end - begin);
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    if (is_executable_file(candidate)) return candidate;
    begin = end + 1;
  }
  throw PlotError(std::string(kGnuplotMissing) + " ('" + name + "' is not on PATH)");
}

void run_gnuplot(const fs::path& gnuplot, const fs::path& script,
                 const std::vector<fs::path>& outputs) {
  // stdin from /dev/null, stdout and stderr into files beside the script.
  const fs::path work = script.parent_path();
  const fs::path out_file = work / "gnuplot.stdout";
  const fs::path err_file = work / "gnuplot.stderr";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::string arg0 = gnuplot.string();
  std::string arg1 = script.string();
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, arg0.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw PlotError("cannot run gnuplot '" + arg0 + "': " + system_message(rc));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw PlotError("waiting for gnuplot failed: " + system_message(errno));
  }

  // A failure says how gnuplot ended and what it printed on stderr.
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string err;
    try {
      err = read_text_file(err_file);
    } catch (const PlotError&) {
    }
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    const std::string how = WIFEXITED(status)
                                ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                : "was killed by signal " + std::to_string(WTERMSIG(status));
    throw PlotError("gnuplot " + how + " running '" + script.string() + "'" +
                    (err.empty() ? std::string() : ":\n" + err));
  }

  // A success must have written every output.
  for (const fs::path& p : outputs) {
    std::error_code ec;
    const auto size = fs::file_size(p, ec);
    if (ec || size == 0) {
      throw PlotError("gnuplot did not write '" + p.string() + "'" +
                      (ec ? ": " + ec.message() : std::string(" (empty file)")));
    }
  }
}

std::string process_tag() { return std::to_string(::getpid()); }

// ---------------------------------------------------------------------------
// Temporary directories
// ---------------------------------------------------------------------------

TreeGuard::~TreeGuard() {
  if (p_.empty()) return;
  std::error_code ec;
  fs::remove_all(p_, ec);
}

WorkDir::WorkDir()
    : path_(fs::temp_directory_path() /
            ("saltus-plot-" + process_tag() + "-" + std::to_string(work_counter.fetch_add(1)))),
      guard_(path_) {
  std::error_code ec;
  fs::remove_all(path_, ec);
  fs::create_directories(path_, ec);
  if (ec) throw PlotError("cannot create '" + path_.string() + "': " + ec.message());
}

// ---------------------------------------------------------------------------
// Files
// ---------------------------------------------------------------------------

std::string read_text_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw PlotError("cannot open '" + p.string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw PlotError("cannot read '" + p.string() + "'");
  return std::move(s).str();
}

void write_text_file(const fs::path& p, const std::string& data) {
  std::ofstream out(p, std::ios::binary);
  out << data;
  out.flush();
  if (!out) throw PlotError("cannot write '" + p.string() + "'");
}

// ---------------------------------------------------------------------------
// Script text
// ---------------------------------------------------------------------------

std::string gq(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "''";
    else
      out += c;
  }
  return out + "'";
}

std::string gq(const fs::path& p) { return gq(p.string()); }

std::string dq(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string literal_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::strchr("^_@&~{}", c) != nullptr) out += '\\';
    out += c;
  }
  return out;
}

std::string num(double v, int precision) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::setprecision(precision) << v;
  return s.str();
}

std::string fixed(double v, int decimals) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::fixed << std::setprecision(decimals) << v;
  return s.str();
}

}  // namespace saltus::detail
