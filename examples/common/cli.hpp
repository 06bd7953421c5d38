#pragma once
// Shared command line, parameter files and summary output of the icedem example programs.
//
// Options: --name=value or --name value, SI units; --help prints every option with its default
// and meaning. Unknown options, malformed numbers and non-physical values end the program with
// exit status 2 and one line on stderr naming the option.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <icedem/core/dispatch.hpp>
#include <icedem/core/error.hpp>
#include <icedem/io/atomic_file.hpp>
#include <icedem/particles/packing.hpp>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace icedem::cli {

/// Thrown for bad usage; main() maps it to exit status 2 and one line.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// Thrown when a result the program would report is not a finite number (exit status 1): a
/// NaN or Inf never reaches a summary as a value.
struct ResultError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A flat JSON object of numbers, strings and booleans (parameter files, summaries).
class Json {
 public:
  /// A number; a NaN or Inf is a ResultError naming the key (set_na() for "not applicable").
  void set(const std::string& k, double v) {
    if (!std::isfinite(v))
      throw ResultError("result '" + k + "' is not a finite number (" + std::to_string(v) + ")");
    put(k, num(v));
  }
  /// A value that does not apply to this run (written as null), e.g. a shadow factor without
  /// an isolated reference run.
  void set_na(const std::string& k) { put(k, "null"); }
  /// v where it is defined, null where the quantity does not apply (NaN by construction: a
  /// ratio to a reference that was not run, a fit with too few samples).
  void set_or_na(const std::string& k, double v) { std::isfinite(v) ? set(k, v) : set_na(k); }
  void set(const std::string& k, long long v) { put(k, std::to_string(v)); }
  void set(const std::string& k, int v) { put(k, std::to_string(v)); }
  void set(const std::string& k, std::size_t v) { put(k, std::to_string(v)); }
  void set(const std::string& k, std::int64_t v, int) { put(k, std::to_string(v)); }
  void set(const std::string& k, bool v) { put(k, v ? "true" : "false"); }
  void set(const std::string& k, const std::string& v) { put(k, quote(v)); }
  void set(const std::string& k, const char* v) { put(k, quote(v)); }
  /// A raw JSON value (array or nested object) written as given.
  void set_raw(const std::string& k, const std::string& raw) { put(k, raw); }
  [[nodiscard]] std::string str() const {
    std::string s = "{";
    for (std::size_t i = 0; i < keys_.size(); ++i) {
      if (i) s += ", ";
      s += quote(keys_[i]) + ": " + vals_[i];
    }
    return s + "}";
  }
  static std::string num(double v) {
    if (!std::isfinite(v)) return "null";
    std::ostringstream o;
    o.precision(10);
    o << v;
    return o.str();
  }
  static std::string quote(const std::string& v) {
    std::string s = "\"";
    for (char c : v) {
      if (c == '"' || c == '\\') s += '\\';
      if (c == '\n') {
        s += "\\n";
        continue;
      }
      s += c;
    }
    return s + "\"";
  }

  /// Parses a flat JSON object {"key": number | "string" | true | false, ...}.
  static std::map<std::string, std::string> parse_flat(const std::string& text,
                                                       const std::string& where) {
    std::map<std::string, std::string> out;
    std::size_t i = 0;
    auto ws = [&] {
      while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    };
    auto fail = [&](const std::string& why) {
      throw UsageError(where + ": " + why + " at offset " + std::to_string(i));
    };
    auto str = [&]() {
      if (text[i] != '"') fail("expected a string");
      std::string s;
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (text[i] == '\\' && i + 1 < text.size()) ++i;
        s += text[i];
      }
      if (i >= text.size()) fail("unterminated string");
      ++i;
      return s;
    };
    ws();
    if (i >= text.size() || text[i] != '{') fail("expected '{'");
    ++i;
    ws();
    if (i < text.size() && text[i] == '}') {
      ++i;
      ws();
      if (i < text.size()) fail("text after the closing '}'");
      return out;
    }
    for (;;) {
      ws();
      const std::string k = str();
      ws();
      if (i >= text.size() || text[i] != ':') fail("expected ':'");
      ++i;
      ws();
      if (i >= text.size()) fail("missing value");
      std::string v;
      if (text[i] == '"') {
        v = str();
      } else if (text[i] == '{' || text[i] == '[') {
        // nested values are skipped (kept raw) by bracket matching
        const char open = text[i], close = open == '{' ? '}' : ']';
        int depth = 0;
        const std::size_t b = i;
        for (; i < text.size(); ++i) {
          if (text[i] == open) ++depth;
          if (text[i] == close && --depth == 0) {
            ++i;
            break;
          }
        }
        v = text.substr(b, i - b);
      } else {
        const std::size_t b = i;
        while (i < text.size() && text[i] != ',' && text[i] != '}' &&
               !std::isspace(static_cast<unsigned char>(text[i])))
          ++i;
        v = text.substr(b, i - b);
      }
      if (out.count(k)) fail("key '" + k + "' given twice");
      out[k] = v;
      ws();
      if (i < text.size() && text[i] == ',') {
        ++i;
        continue;
      }
      if (i < text.size() && text[i] == '}') break;
      fail("expected ',' or '}'");
    }
    ++i;
    ws();
    if (i < text.size()) fail("text after the closing '}'");
    return out;
  }

 private:
  void put(const std::string& k, std::string v) {
    for (std::size_t i = 0; i < keys_.size(); ++i)
      if (keys_[i] == k) {
        vals_[i] = std::move(v);
        return;
      }
    keys_.push_back(k);
    vals_.push_back(std::move(v));
  }
  std::vector<std::string> keys_, vals_;
};

/// The values a numeric option accepts: [lo, hi], either end open. Every number read from the
/// option is checked against it (num(), positive(), ...), and --help shows it.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  [[nodiscard]] bool set() const { return std::isfinite(lo) || std::isfinite(hi); }
  [[nodiscard]] bool contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  [[nodiscard]] std::string str() const {
    std::ostringstream o;
    o << (lo_open ? '(' : '[') << lo << ", " << hi << (hi_open ? ')' : ']');
    return o.str();
  }
};
/// (lo, hi]: a positive quantity with an upper bound.
inline Range positive_up_to(double hi) { return {0, hi, true, false}; }
/// [lo, hi].
inline Range within(double lo, double hi) { return {lo, hi, false, false}; }

/// Declarative options: declare each with a default, a help line and (numbers) the range of
/// values it accepts, then parse().
class Options {
 public:
  Options(std::string program, std::string about)
      : prog_(std::move(program)), about_(std::move(about)) {}

  /// Declares an option; declaring it again replaces its default, help and range (a program
  /// may re-default a common option).
  void add(const std::string& name, const std::string& def, const std::string& help,
           Range range = {}) {
    if (opts_.find(name) == opts_.end()) order_.push_back(name);
    opts_[name] = Opt{def, help, false, {}, false, range};
  }
  void flag(const std::string& name, const std::string& help) { add(name, "false", help); }
  [[nodiscard]] const std::string& program() const { return prog_; }
  /// Every declared option, in declaration order.
  [[nodiscard]] const std::vector<std::string>& names() const { return order_; }

  /// Parses argv. Returns false when --help was printed (the caller exits 0).
  bool parse(int argc, char** argv) {
    for (int k = 1; k < argc; ++k) {
      std::string a = argv[k];
      if (a == "--help" || a == "-h") {
        print_help(std::cout);
        return false;
      }
      if (a.rfind("--", 0) != 0)
        throw UsageError("unexpected argument '" + a + "' (options start with --)");
      std::string name = a.substr(2), value;
      const auto eq = name.find('=');
      const bool has_eq = eq != std::string::npos;
      if (has_eq) value = name.substr(eq + 1), name = name.substr(0, eq);
      auto it = opts_.find(name);
      if (it == opts_.end()) throw UsageError("unknown option --" + name + " (see --help)");
      if (!has_eq) {
        if (it->second.def == "false" || it->second.def == "true") {
          // a flag: --quiet alone means true; an explicit value may follow only with '='
          value = "true";
        } else {
          // "--a --b": --a has no value (a value that starts with -- is given as --a=--v)
          if (k + 1 >= argc || std::string_view(argv[k + 1]).rfind("--", 0) == 0)
            throw UsageError("option --" + name + " needs a value");
          value = argv[++k];
        }
      }
      it->second.value = value;
      it->second.set = true;
    }
    return true;
  }

  /// Applies a parameter file (flat JSON); command-line values win over the file.
  void apply_params_file(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw UsageError("--params: cannot open '" + path + "'");
    std::stringstream ss;
    ss << in.rdbuf();
    const auto kv = Json::parse_flat(ss.str(), "--params " + path);
    for (const auto& [k, v] : kv) {
      auto it = opts_.find(k);
      if (it == opts_.end() || it->second.set)
        continue;  // unknown keys are other programs' business
      it->second.value = v;
      it->second.from_file = true;
    }
  }

  [[nodiscard]] bool given(const std::string& name) const { return get(name).set; }
  [[nodiscard]] std::string str(const std::string& name) const {
    const auto& o = get(name);
    return o.set || o.from_file ? o.value : o.def;
  }
  [[nodiscard]] bool flag_value(const std::string& name) const {
    const std::string v = str(name);
    if (v == "true" || v == "1") return true;
    if (v == "false" || v == "0") return false;
    throw UsageError("--" + name + " = " + v + ": must be true or false");
  }
  [[nodiscard]] double num(const std::string& name) const {
    const double x = parsed<double>(
        name, [](const std::string& v, std::size_t* used) { return std::stod(v, used); },
        "a number");
    if (!std::isfinite(x)) throw UsageError("--" + name + " = " + str(name) + ": must be finite");
    check_range(name, x);
    return x;
  }
  [[nodiscard]] double positive(const std::string& name) const {
    const double x = num(name);
    if (!(x > 0)) throw UsageError("--" + name + " = " + str(name) + ": must be > 0");
    return x;
  }
  [[nodiscard]] double non_negative(const std::string& name) const {
    const double x = num(name);
    if (!(x >= 0)) throw UsageError("--" + name + " = " + str(name) + ": must be >= 0");
    return x;
  }
  [[nodiscard]] double in_range(const std::string& name, double lo, double hi, bool open_lo = false,
                                bool open_hi = false) const {
    const double x = num(name);
    const bool ok = (open_lo ? x > lo : x >= lo) && (open_hi ? x < hi : x <= hi);
    if (!ok) {
      std::ostringstream o;
      o << "--" << name << " = " << str(name) << ": must be in " << (open_lo ? '(' : '[') << lo
        << ", " << hi << (open_hi ? ')' : ']');
      throw UsageError(o.str());
    }
    return x;
  }
  [[nodiscard]] long long integer(const std::string& name, long long lo, long long hi) const {
    const long long x = parsed<long long>(
        name, [](const std::string& v, std::size_t* used) { return std::stoll(v, used); },
        "an integer");
    check_range(name, static_cast<double>(x));
    const std::string v = str(name);
    if (x < lo || x > hi)
      throw UsageError("--" + name + " = " + v + ": must be in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "]");
    return x;
  }

  void print_help(std::ostream& os) const {
    os << prog_ << ": " << about_ << "\n\nOptions (SI units; --name=value or --name value):\n";
    for (const auto& n : order_) {
      const auto& o = opts_.at(n);
      std::string left = "  --" + n +
                         (o.def == "false" || o.def == "true"
                              ? ""
                              : "=" + (o.def.empty() ? std::string("...") : o.def));
      os << left;
      if (left.size() < 34)
        os << std::string(34 - left.size(), ' ');
      else
        os << "\n" << std::string(34, ' ');
      os << o.help;
      if (o.range.set()) os << " {" << o.range.str() << "}";
      os << "\n";
    }
    os << "  --help                          this text\n";
  }

 private:
  struct Opt {
    std::string def, help;
    bool set = false;
    std::string value;
    bool from_file = false;
    Range range;
  };
  // --name read whole by `read` (std::stod, std::stoll): text left over is refused
  template <class T, class Read>
  T parsed(const std::string& name, Read&& read, const char* kind) const {
    const std::string v = str(name);
    std::size_t used = 0;
    T x{};
    try {
      x = read(v, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != v.size())
      throw UsageError("--" + name + " = '" + v + "': not " + kind);
    return x;
  }
  void check_range(const std::string& name, double x) const {
    const Range& r = get(name).range;
    if (r.set() && !r.contains(x))
      throw UsageError("--" + name + " = " + str(name) + ": must be in " + r.str());
  }
  [[nodiscard]] const Opt& get(const std::string& name) const {
    auto it = opts_.find(name);
    if (it == opts_.end()) throw std::logic_error("option not declared: " + name);
    return it->second;
  }
  std::string prog_, about_;
  std::vector<std::string> order_;
  std::map<std::string, Opt> opts_;
};

/// Inputs that ISO 19906's formulas refuse (an InputError whose message starts with the symbol
/// of the input: "mu (...", "H_B/...") as bad input naming the options that gave that input:
/// `fields` maps a message prefix to the options; `what` names the inputs when none matches.
struct SymbolOptions {
  const char* prefix;
  std::vector<const char*> options;
};
inline UsageError iso_refusal(const Options& o, const std::string& m,
                              const std::vector<SymbolOptions>& fields, const std::string& what) {
  std::string named;
  for (const auto& f : fields)
    if (m.rfind(f.prefix, 0) == 0) {
      for (const char* k : f.options)
        named += (named.empty() ? "--" : ", --") + std::string(k) + " = " + o.str(k);
      break;
    }
  return UsageError((named.empty() ? what : named) + ": ISO 19906 cannot take it: " + m);
}

/// --packing as a lattice (bad names refused naming the option).
inline pack::Lattice lattice_option(const Options& o) {
  try {
    return pack::parse_lattice(o.str("packing"));
  } catch (const InputError&) {
    throw UsageError("--packing = " + o.str("packing") + ": must be sc, fcc or hcp");
  }
}

/// Declares the options every example shares (issue: common command line).
inline void add_common(Options& o, const std::string& out_default) {
  o.add("particle-diameter", "0.05", "particle diameter d [m]", positive_up_to(10));
  o.add("packing", "sc", "lattice: sc, fcc or hcp");
  o.add("jitter", "0",
        "random offset of each centre per axis, fraction of d (<= 0.025: two neighbours never "
        "overlap by more than the 5 % a bond accepts)",
        within(0, 0.025));
  o.add("radius-scatter", "0", "radii shrink by a random fraction in [0, value)",
        {0, 0.5, false, true});
  o.add("density", "920", "ice density [kg/m^3]", within(10, 1e5));
  o.add("bond-modulus", "1e9", "bond modulus E_b [Pa] (k_n = E_b / (R_a + R_b))",
        within(1e6, 1e13));
  o.add("stiffness-ratio", "2.5", "kappa = k_n / k_s [-]", within(0.1, 100));
  o.add("bond-radius", "1", "bond radius multiplier lambda [-]", positive_up_to(2));
  o.add("bond-tensile-strength", "0.6e6", "normal bond strength sigma_b^n [Pa]",
        positive_up_to(1e10));
  o.add("bond-shear-strength", "0.6e6", "shear bond strength (cohesion) sigma_b^s [Pa]",
        positive_up_to(1e10));
  o.add("bond-friction", "0.3", "Mohr-Coulomb bond friction mu_b [-]", within(0, 10));
  o.add("strength-cov", "0", "per-bond strength scatter, coefficient of variation (normal) [-]",
        {0, 0.5, false, true});
  o.add("friction", "0.3", "particle-particle friction coefficient [-]", within(0, 10));
  o.add("restitution", "0.5", "particle-particle restitution coefficient", positive_up_to(1));
  o.add("timestep", "0", "time step [s]; 0: 0.2 of the guard's critical step", within(0, 1));
  o.add("seed", "1", "random seed (packing irregularity, strength scatter)");
  o.add("threads", "0", "OpenMP threads; 0: OpenMP's default", within(0, 1024));
  o.add("out", out_default, "output directory");
  o.add("vtk-every", "0", "write a VTK frame every N steps (0: none)", within(0, 1e12));
  o.add("params", "", "parameter file (JSON) from the calibration; options given here win");
  o.flag("quiet", "no progress on stderr");
}

/// Declares --scalar: the floating-point type of the whole simulation (double or float), or
/// mixed: double, with the bonds' loads and normals kept in float between steps.
inline void add_scalar_option(Options& o) {
  o.add("scalar", "double",
        "floating-point type: double, float (the whole simulation: to measure what single "
        "precision costs) or mixed (double, the bond loads stored in float: 44 B per bond less)");
}
/// Calls run.template operator()<S, State>() with (S, State) = (double, double), (float,
/// float) or (double, float) as --scalar names double, float or mixed; any other value is a
/// usage error (exit status 2).
template <class F>
int with_scalar(const Options& o, F&& run) {
  const std::string s = o.str("scalar");
  if (s == "float") return run.template operator()<float, float>();
  if (s == "mixed") return run.template operator()<double, float>();
  if (s != "double") throw UsageError("--scalar = " + s + ": must be double, float or mixed");
  return run.template operator()<double, double>();
}
/// The name of a (scalar, bond state) pair as --scalar spells it.
template <class S, class State>
constexpr const char* scalar_name() {
  return sizeof(S) == 4 ? "float" : sizeof(State) == 4 ? "mixed" : "double";
}

/// The most particles a program here builds, and about how much memory each takes (particle
/// store, bonds, neighbour list: docs/performance.md), and the most steps it runs.
inline constexpr double max_particles = 2e7;
inline constexpr double bytes_per_particle = 1.5e3;
inline constexpr double max_steps = 1e9;

/// A scene of about n particles is refused, before it is built, when it exceeds max_particles;
/// `what` names the options that set its size.
inline void check_particles(double n, const std::string& what) {
  if (n <= max_particles) return;
  std::ostringstream os;
  os.precision(3);
  os << what << ": about " << n << " particles (" << n * bytes_per_particle / 1073741824.0
     << " GiB at " << bytes_per_particle << " B each), above the " << max_particles
     << " a program here builds";
  throw UsageError(os.str());
}

/// The output directory of --out, ready before anything is built: created if missing, refused
/// (naming --out) when it is empty, a file, or not writable; temporaries that an interrupted
/// atomic write left behind (name.tmp<digits>) are removed.
inline std::filesystem::path prepare_out(const Options& o, const std::string& name = "out") {
  namespace fs = std::filesystem;
  const fs::path out = o.str(name);
  if (out.empty()) throw UsageError("--" + name + ": must not be empty");
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw UsageError("--" + name + " = " + out.string() + ": exists and is not a directory");
  fs::create_directories(out, ec);
  if (ec)
    throw UsageError("--" + name + " = " + out.string() + ": cannot create it (" + ec.message() +
                     ")");
  const fs::path probe = out / ".icedem_write_test";
  {
    std::ofstream t(probe);
    if (!t)
      throw UsageError("--" + name + " = " + out.string() + ": cannot write into it (" +
                       std::strerror(errno) + ")");
  }
  fs::remove(probe, ec);
  for (const auto& e : fs::directory_iterator(out, ec)) {
    const std::string f = e.path().filename().string();
    const auto t = f.rfind(".tmp");
    if (t == std::string::npos || t + 4 >= f.size()) continue;
    if (f.find_first_not_of("0123456789", t + 4) != std::string::npos) continue;
    fs::remove(e.path(), ec);
  }
  return out;
}

/// Writes summary.json atomically and prints the same object as the last stdout line.
inline void finish(const Json& j, const std::filesystem::path& out_dir) {
  io::write_atomic(out_dir / "summary.json", j.str() + "\n");
  std::cout << j.str() << std::endl;
}

/// Wall clock in seconds since construction.
struct Stopwatch {
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
};

/// What a program says before its run starts (the scene it built, notes on its parameters) is
/// held back until start_log(): a run refused for bad input, which may be found only once the
/// scene is built (a time step above the limit, a checkpoint that does not fit), prints its one
/// error line and nothing else. The programs call start_log() as the first step is taken;
/// guarded_main lets held lines out when the program ends normally or fails at run time.
struct HeldLog {
  std::ostringstream held;
  bool open = false;
};
inline HeldLog& held_log() {
  static HeldLog l;
  return l;
}
inline std::ostream& info() { return held_log().open ? std::cerr : held_log().held; }
inline void start_log() {
  auto& l = held_log();
  if (l.open) return;
  l.open = true;
  std::cerr << l.held.str() << std::flush;
  l.held.str("");
}

/// Runs body(); maps bad input to exit status 2 and one line, other failures to 1.
template <class F>
int guarded_main(const char* prog, F&& body) {
  // one line whatever the message holds (a name read from a file may carry a newline)
  auto line = [](const char* what) {
    std::string s;
    for (const char* c = what; *c; ++c) {
      if (*c == '\n')
        s += "\\n";
      else if (static_cast<unsigned char>(*c) < 32)
        s += '?';
      else
        s += *c;
    }
    return s;
  };
  try {
    icedem::cpu::check_environment();  // before anything is read or written
    const int rc = body();
    start_log();
    return rc;
  } catch (const UsageError& e) {
    std::cerr << prog << ": " << line(e.what()) << "\n";
    return 2;
  } catch (const icedem::InputError& e) {
    std::cerr << prog << ": " << line(e.what()) << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    start_log();
    std::cerr << prog << ": error: out of memory (the scene is too large for this machine)\n";
    return 1;
  } catch (const std::exception& e) {
    start_log();
    std::cerr << prog << ": error: " << line(e.what()) << "\n";
    return 1;
  }
}

/// Runs the plotting script with Debian's python (matplotlib) as a child process with an
/// argument vector (no shell: a path with quotes or $(...) is passed as it is); quiet sends its
/// output to /dev/null. A failed plot is a warning (the results are written already).
inline void plot(const std::filesystem::path& script, const std::vector<std::string>& args,
                 bool quiet) {
  std::string py = "/usr/bin/python3";
  if (!std::filesystem::exists(py)) py = "python3";
  std::vector<std::string> argv_s = {py, script.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (quiet) {
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  }
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, py.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  int status = 0;
  const bool ok =
      err == 0 && waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok)
    std::cerr << "warning: plotting failed (" << py << " " << script.string()
              << (err ? std::string(": ") + std::strerror(err) : std::string()) << ")\n";
}

/// The keys of a summary.json (its last line, a flat JSON object); `option` names the option
/// that gave the path in error messages.
inline std::map<std::string, std::string> read_summary(const std::string& path,
                                                       const std::string& option) {
  std::ifstream in(path);
  if (!in) throw UsageError(option + ": cannot open '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  const auto nl = text.rfind('\n');
  if (nl != std::string::npos) text = text.substr(nl + 1);  // the last line
  return Json::parse_flat(text, option + " " + path);
}
inline std::string summary_string(const std::map<std::string, std::string>& j,
                                  const std::string& key, const std::string& path) {
  const auto it = j.find(key);
  if (it == j.end())
    throw UsageError(path + ": no key '" + key + "' (not a summary of the program expected)");
  return it->second;
}
inline double summary_number(const std::map<std::string, std::string>& j, const std::string& key,
                             const std::string& path) {
  const std::string v = summary_string(j, key, path);
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(v, &used);
  } catch (...) {
    used = 0;
  }
  if (used == 0 || used != v.size() || !std::isfinite(x))
    throw UsageError(path + ": '" + key + "' is not a number");
  return x;
}

/// The options that never shape a run's state: where its output goes and how it is shown.
inline bool output_option(const std::string& name) {
  for (const char* k : {"out", "quiet", "threads", "vtk-every", "no-plot", "params",
                        "checkpoint-every", "restart", "csv-every"})
    if (name == k) return true;
  return false;
}
/// The run's configuration as "--name = value" lines: every declared option but the output
/// ones and those in `except`, in declaration order, values as given (after --params).
inline std::string configuration(const Options& o, const std::vector<std::string>& except = {}) {
  std::string c;
  for (const auto& k : o.names()) {
    if (output_option(k)) continue;
    bool skip = false;
    for (const auto& e : except) skip = skip || k == e;
    if (!skip) c += "--" + k + " = " + o.str(k) + "\n";
  }
  return c;
}

/// state_hash as 16 hex digits (JSON numbers cannot hold 64 bits exactly).
inline std::string hex64(std::uint64_t h) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int k = 15; k >= 0; --k, h >>= 4) s[static_cast<std::size_t>(k)] = digits[h & 15u];
  return s;
}

}  // namespace icedem::cli
