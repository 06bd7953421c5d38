#pragma once
// Shared command line, parameter files and summary output of the icedem example programs.
//
// Options: --name=value or --name value, SI units; --help prints every option with its default
// and meaning. Unknown options, malformed numbers and non-physical values end the program with
// exit status 2 and one line on stderr naming the option.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <icedem/core/error.hpp>
#include <icedem/io/atomic_file.hpp>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace icedem::cli {

/// Thrown for bad usage; main() maps it to exit status 2 and one line.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A flat JSON object of numbers, strings and booleans (parameter files, summaries).
class Json {
 public:
  void set(const std::string& k, double v) { put(k, num(v)); }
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
    if (i < text.size() && text[i] == '}') return out;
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
      out[k] = v;
      ws();
      if (i < text.size() && text[i] == ',') {
        ++i;
        continue;
      }
      if (i < text.size() && text[i] == '}') break;
      fail("expected ',' or '}'");
    }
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

/// Declarative options: declare each with a default and a help line, then parse().
class Options {
 public:
  Options(std::string program, std::string about)
      : prog_(std::move(program)), about_(std::move(about)) {}

  /// Declares an option; declaring it again replaces its default and help (a program may
  /// re-default a common option).
  void add(const std::string& name, const std::string& def, const std::string& help) {
    if (opts_.find(name) == opts_.end()) order_.push_back(name);
    opts_[name] = Opt{def, help, false, {}, false};
  }
  void flag(const std::string& name, const std::string& help) { add(name, "false", help); }
  [[nodiscard]] const std::string& program() const { return prog_; }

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
          if (k + 1 >= argc) throw UsageError("option --" + name + " needs a value");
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
    const std::string v = str(name);
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(v, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != v.size())
      throw UsageError("--" + name + " = '" + v + "': not a number");
    if (!std::isfinite(x)) throw UsageError("--" + name + " = " + v + ": must be finite");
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
    const std::string v = str(name);
    std::size_t used = 0;
    long long x = 0;
    try {
      x = std::stoll(v, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != v.size())
      throw UsageError("--" + name + " = '" + v + "': not an integer");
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
      os << o.help << "\n";
    }
    os << "  --help                          this text\n";
  }

 private:
  struct Opt {
    std::string def, help;
    bool set = false;
    std::string value;
    bool from_file = false;
  };
  [[nodiscard]] const Opt& get(const std::string& name) const {
    auto it = opts_.find(name);
    if (it == opts_.end()) throw std::logic_error("option not declared: " + name);
    return it->second;
  }
  std::string prog_, about_;
  std::vector<std::string> order_;
  std::map<std::string, Opt> opts_;
};

/// Declares the options every example shares (issue: common command line).
inline void add_common(Options& o, const std::string& out_default) {
  o.add("particle-diameter", "0.05", "particle diameter d [m]");
  o.add("packing", "sc", "lattice: sc, fcc or hcp");
  o.add("jitter", "0", "random offset of each centre, fraction of d, in [0, 0.2]");
  o.add("radius-scatter", "0",
        "radii shrink by a random fraction in [0, value), value in [0, 0.5)");
  o.add("density", "920", "ice density [kg/m^3]");
  o.add("bond-modulus", "1e9", "bond modulus E_b [Pa] (k_n = E_b / (R_a + R_b))");
  o.add("stiffness-ratio", "2.5", "kappa = k_n / k_s [-]");
  o.add("bond-radius", "1", "bond radius multiplier lambda [-]");
  o.add("bond-tensile-strength", "0.6e6", "normal bond strength sigma_b^n [Pa]");
  o.add("bond-shear-strength", "0.6e6", "shear bond strength (cohesion) sigma_b^s [Pa]");
  o.add("bond-friction", "0.3", "Mohr-Coulomb bond friction mu_b [-]");
  o.add("strength-cov", "0", "per-bond strength scatter, coefficient of variation (normal) [-]");
  o.add("friction", "0.3", "particle-particle friction coefficient [-]");
  o.add("restitution", "0.5", "particle-particle restitution coefficient in (0, 1]");
  o.add("timestep", "0", "time step [s]; 0: 0.2 of the guard's critical step");
  o.add("seed", "1", "random seed (packing irregularity, strength scatter)");
  o.add("threads", "0", "OpenMP threads; 0: OpenMP's default");
  o.add("out", out_default, "output directory");
  o.add("vtk-every", "0", "write a VTK frame every N steps (0: none)");
  o.add("params", "", "parameter file (JSON) from the calibration; options given here win");
  o.flag("quiet", "no progress on stderr");
}

/// Declares --scalar: the floating-point type of the whole simulation (double or float).
inline void add_scalar_option(Options& o) {
  o.add("scalar", "double",
        "floating-point type of the whole simulation: double or float (float: to measure what "
        "single precision costs)");
}
/// Calls run.template operator()<S>() with S = double or float as --scalar names it; any other
/// value is a usage error (exit status 2).
template <class F>
int with_scalar(const Options& o, F&& run) {
  const std::string s = o.str("scalar");
  if (s == "float") return run.template operator()<float>();
  if (s != "double") throw UsageError("--scalar = " + s + ": must be double or float");
  return run.template operator()<double>();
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

/// Runs body(); maps bad input to exit status 2 and one line, other failures to 1.
template <class F>
int guarded_main(const char* prog, F&& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << prog << ": " << e.what() << "\n";
    return 2;
  } catch (const icedem::InputError& e) {
    std::cerr << prog << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << prog << ": error: " << e.what() << "\n";
    return 1;
  }
}

/// Runs the plotting script with Debian's python (matplotlib); a missing python is a warning.
inline void plot(const std::filesystem::path& script, const std::vector<std::string>& args,
                 bool quiet) {
  std::string py = "/usr/bin/python3";
  if (!std::filesystem::exists(py)) py = "python3";
  std::string cmd = py + " \"" + script.string() + "\"";
  for (const auto& a : args) cmd += " \"" + a + "\"";
  if (quiet) cmd += " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) std::cerr << "warning: plotting failed (" << cmd << ")\n";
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

/// state_hash as 16 hex digits (JSON numbers cannot hold 64 bits exactly).
inline std::string hex64(std::uint64_t h) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int k = 15; k >= 0; --k, h >>= 4) s[static_cast<std::size_t>(k)] = digits[h & 15u];
  return s;
}

}  // namespace icedem::cli
