// Checkpoint and restart (io/checkpoint.hpp, Simulation::save_checkpoint / load_checkpoint):
// bitwise restart equivalence on a fragmenting impact, the watchdog leaving the last good
// checkpoint on disk, clear errors for bad files, and a fuzz test of the reader.
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "../../common/scenes.hpp"

using namespace icedem;
using Catch::Matchers::Contains;

namespace {
namespace fs = std::filesystem;

fs::path out_dir() {
  fs::path p = fs::path(ICEDEM_TEST_OUTPUT_DIR) / "checkpoint";
  fs::create_directories(p);
  return p;
}

template <class Sim>
bool same_cracks(const Sim& a, const Sim& b) {
  const auto &x = a.cracks().events(), &y = b.cracks().events();
  if (x.size() != y.size()) return false;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (x[k].time != y[k].time || x[k].step != y[k].step || x[k].id_a != y[k].id_a ||
        x[k].id_b != y[k].id_b || x[k].position != y[k].position || x[k].mode != y[k].mode ||
        x[k].term != y[k].term || x[k].ratio != y[k].ratio || x[k].energy != y[k].energy)
      return false;
  return true;
}

// step size: half the guard's limit of the fresh block (the plate contact sets it)
template <class S, class I>
S impact_dt() {
  auto s = scenes::crushed_block<S, I>();
  return static_cast<S>(0.5 * s.timestep_limit().dt_crit);
}

template <class S, class I, class State = S>
void check_restart(const std::vector<std::int64_t>& stops, std::int64_t total) {
  const S dt = impact_dt<S, I>();
  auto straight = scenes::crushed_block<S, I, NoBodyForce<S>, State>();
  straight.options().track_energy = true;
  straight.run(total, dt);
  // the scene really breaks bonds and has frictional contacts at the end
  REQUIRE(straight.cracks().size() > 20);
  REQUIRE(straight.active_contacts() > 5);
  REQUIRE(straight.structure(0).contacts > 0);

  auto sim = scenes::crushed_block<S, I, NoBodyForce<S>, State>();
  sim.options().track_energy = true;
  std::int64_t done = 0;
  std::size_t cracks_at_first_stop = 0;
  for (const std::int64_t stop : stops) {
    sim.run(stop - done, dt);
    done = stop;
    if (cracks_at_first_stop == 0) cracks_at_first_stop = sim.cracks().size();
    // one file per scalar and integrator: ctest -j runs the test cases as parallel processes
    const fs::path file = out_dir() / (std::string("restart_") + I::name + "_" +
                                       (sizeof(S) == 4       ? "float"
                                        : sizeof(State) == 4 ? "mixed"
                                                             : "double") +
                                       ".ickp");
    sim.save_checkpoint(file);
    // a new process would build the same scene
    auto fresh = scenes::crushed_block<S, I, NoBodyForce<S>, State>();
    fresh.options().track_energy = true;
    fresh.load_checkpoint(file);
    CHECK(fresh.state_hash() == sim.state_hash());
    sim = std::move(fresh);
  }
  sim.run(total - done, dt);
  INFO("cracks at the first stop " << cracks_at_first_stop << ", at the end "
                                   << straight.cracks().size());
  CHECK(cracks_at_first_stop > 0);                         // stopped while breaking
  CHECK(cracks_at_first_stop < straight.cracks().size());  // and breaking went on after
  CHECK(sim.state_hash() == straight.state_hash());
  CHECK(same_cracks(sim, straight));
  CHECK(sim.rebuilds() == straight.rebuilds());
  CHECK(sim.structure(0).force == straight.structure(0).force);
  CHECK(sim.energy().total() == straight.energy().total());
  // everything a checkpoint holds is equal, byte for byte
  CHECK(sim.checkpoint_bytes() == straight.checkpoint_bytes());
}

// Walks the sections of a valid checkpoint: offset and length of each payload.
struct Layout {
  struct Sec {
    std::string head;  // tag (4 bytes)
    std::string payload;
  };
  std::string header;
  std::vector<Sec> secs;
  explicit Layout(const std::string& f) : header(f.substr(0, io::ckpt::header_bytes)) {
    std::size_t at = io::ckpt::header_bytes;
    while (at < f.size()) {
      std::uint64_t len;
      std::memcpy(&len, f.data() + at + 4, 8);  // little-endian host (x86 / arm64 CI)
      secs.push_back({f.substr(at, 4), f.substr(at + 12, static_cast<std::size_t>(len))});
      at += 12 + static_cast<std::size_t>(len) + 8;
    }
  }
  // reassembles with fresh lengths and checksums: a corruption the checksums cannot see
  [[nodiscard]] std::string seal() const {
    std::string f = header;
    for (const auto& s : secs) {
      std::string block = s.head;
      const std::uint64_t len = s.payload.size();
      block.append(reinterpret_cast<const char*>(&len), 8);
      block += s.payload;
      const std::uint64_t sum = io::ckpt::fnv1a(block.data(), block.size());
      block.append(reinterpret_cast<const char*>(&sum), 8);
      f += block;
    }
    return f;
  }
};

template <class Sim>
std::string load_error(Sim& sim, std::string bytes) {
  try {
    sim.restore_checkpoint(std::move(bytes), "test.ickp");
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("checkpoint: a restarted crush continues bitwise identically (velocity Verlet)",
          "[unit][checkpoint]") {
  // 500 steps of the tilted press: contact at ~step 170, bonds break from ~step 250 on, ~30
  // contacts between fragments and both plates until ~step 520, when the fragments (breaking
  // in the step they fail since issue 15) fly apart. Stops before the first contact, in the
  // middle of the fragmentation (twice in a row) and near the end.
  check_restart<double, VelocityVerlet>({150, 300, 301, 420}, 500);
}

TEST_CASE("checkpoint: a restarted crush continues bitwise identically (leapfrog, float)",
          "[unit][checkpoint]") {
  check_restart<double, Leapfrog>({1, 300}, 500);  // step 1: the staggered start is behind us
  check_restart<float, VelocityVerlet>({300}, 500);
}

TEST_CASE("checkpoint: mixed precision (float bond loads) restarts bitwise, and only as itself",
          "[unit][checkpoint]") {
  check_restart<double, VelocityVerlet, float>({300, 420}, 500);
  // the file says the bond state's scalar: a double file into a mixed simulation and back are
  // refused with the sizes named (before, the float loads would have read the double bytes)
  auto d = scenes::crushed_block<double>();
  auto m = scenes::crushed_block<double, VelocityVerlet, NoBodyForce<double>, float>();
  const double dt = impact_dt<double, VelocityVerlet>();
  d.run(300, dt);
  m.run(300, dt);
  REQUIRE(m.cracks().size() > 0);
  CHECK_THAT(load_error(m, d.checkpoint_bytes()),
             Contains("bond state scalar size: expected 4 bytes (float), found 8 bytes (double)"));
  CHECK_THAT(load_error(d, m.checkpoint_bytes()),
             Contains("bond state scalar size: expected 8 bytes (double), found 4 bytes (float)"));
  // the bond store is 44 B per bond smaller: n_prev, F_s, M_b (3 each), F_n, M_t in float
  CHECK(d.bonds().bytes() - m.bonds().bytes() ==
        static_cast<std::size_t>(d.bonds().size()) * 11 * 4);
}

TEST_CASE("checkpoint: a checkpoint before the first step restarts too", "[unit][checkpoint]") {
  const double dt = impact_dt<double, VelocityVerlet>();
  auto a = scenes::crushed_block<double>();
  auto b = scenes::crushed_block<double>();
  const std::string bytes = b.checkpoint_bytes();
  auto c = scenes::crushed_block<double>();
  c.restore_checkpoint(bytes);
  a.run(400, dt);
  c.run(400, dt);
  CHECK(a.state_hash() == c.state_hash());
}

TEST_CASE(
    "watchdog: a NaN stops the run naming step, particle, bond and stage, the last good "
    "checkpoint stays on disk",
    "[unit][checkpoint][watchdog]") {
  const double dt = impact_dt<double, VelocityVerlet>();
  const fs::path file = out_dir() / "watchdog.ickp";
  fs::remove(file);
  auto sim = scenes::impact_block<double>();
  sim.options().checkpoint_every = 50;
  sim.options().checkpoint_path = file.string();
  sim.run(273, dt);
  // a NaN enters the state from outside between steps 273 and 274: the bond stage of step 274
  // is the first to see it
  sim.particles().v(1, 17) = std::numeric_limits<double>::quiet_NaN();
  std::string msg;
  try {
    sim.run(100, dt);
  } catch (const SimulationError& e) {
    msg = e.what();
  }
  INFO(msg);
  CHECK_THAT(msg, Contains("step 274"));
  CHECK_THAT(msg, Contains("stage 'bonds'"));
  CHECK_THAT(msg, Contains("particle id 17"));
  CHECK_THAT(msg, Contains(", bond "));
  CHECK_THAT(msg, Contains("last good checkpoint: " + file.string() + " (step 250)"));
  CHECK(sim.steps() == 273);  // the failing step did not count
  auto back = scenes::impact_block<double>();
  back.load_checkpoint(file);
  CHECK(back.steps() == 250);
  CHECK(back.particles().v.allFinite());
  // nothing else was left beside it (the temporary files of the atomic writes are gone)
  int files = 0;
  for (const auto& e : fs::directory_iterator(out_dir()))
    files += e.path().filename().string().rfind("watchdog.ickp", 0) == 0;
  CHECK(files == 1);
}

TEST_CASE("watchdog: a NaN load from a body force is caught in the step it appears",
          "[unit][watchdog]") {
  using Sim = scenes::ImpactSim<double, VelocityVerlet, PointLoads<double>>;
  PointLoads<double> loads;
  loads.add(5, Vec3<double>(1, 0, 0));
  auto base = scenes::impact_block<double, VelocityVerlet, PointLoads<double>>();
  Sim& sim = base;
  sim.body_forces() = loads;
  const double dt = impact_dt<double, VelocityVerlet>();
  sim.run(10, dt);
  sim.body_forces().loads[0].force.x() = std::numeric_limits<double>::infinity();
  std::string msg;
  try {
    sim.step(dt);
  } catch (const SimulationError& e) {
    msg = e.what();
  }
  INFO(msg);
  CHECK_THAT(msg, Contains("non-finite load at step 11"));
  CHECK_THAT(msg, Contains("stage 'contacts, structures and body forces'"));
  CHECK_THAT(msg, Contains("particle id 5 (index 5)"));
}

TEST_CASE("checkpoint: bad files give a FormatError that says what is wrong",
          "[unit][checkpoint]") {
  auto sim = scenes::impact_block<double>();
  sim.run(250, impact_dt<double, VelocityVerlet>());
  const std::string good = sim.checkpoint_bytes();
  const auto h0 = sim.state_hash();
  auto other = scenes::impact_block<double>();
  const auto h1 = other.state_hash();

  CHECK_THAT(load_error(other, good.substr(0, 20)), Contains("truncated file"));
  CHECK_THAT(load_error(other, good.substr(0, good.size() - 9)),
             Contains("truncated file or corrupted length"));
  CHECK_THAT(load_error(other, good + "x"), Contains("no bytes after the END section"));
  CHECK_THAT(load_error(other, "ICEDEMCX" + good.substr(8)), Contains("not an icedem checkpoint"));
  {
    std::string v = good;
    // the next format version; fix the header checksum so the version itself is read
    const auto next = io::ckpt::format_version + 1;
    v[8] = static_cast<char>(next);
    const std::uint64_t s = io::ckpt::fnv1a(v.data(), 24);
    std::memcpy(v.data() + 24, &s, 8);
    CHECK_THAT(
        load_error(other, v),
        Contains("format version: expected " + std::to_string(io::ckpt::oldest_format_version) +
                 " to " + std::to_string(next - 1) + ", found " + std::to_string(next)));
    // and one older than the oldest the reader knows
    v[8] = static_cast<char>(io::ckpt::oldest_format_version - 1);
    const std::uint64_t s2 = io::ckpt::fnv1a(v.data(), 24);
    std::memcpy(v.data() + 24, &s2, 8);
    CHECK_THAT(load_error(other, v),
               Contains("format version: expected 3 to " +
                        std::to_string(io::ckpt::format_version) + ", found 2"));
  }
  {
    std::string v = good;
    std::swap(v[12], v[15]);
    std::swap(v[13], v[14]);
    CHECK_THAT(load_error(other, v), Contains("byte-swapped"));
  }
  {
    std::string v = good;
    v[good.size() / 2] = static_cast<char>(v[good.size() / 2] ^ 0x10);
    CHECK_THAT(load_error(other, v), Contains("checksum"));
    CHECK_THAT(load_error(other, v), Contains("corrupted data"));
  }
  {  // a double checkpoint into a float simulation
    auto f = scenes::impact_block<float>();
    std::string e;
    try {
      f.restore_checkpoint(good, "d.ickp");
    } catch (const FormatError& x) {
      e = x.what();
    }
    CHECK_THAT(e, Contains("scalar size: expected 4 bytes"));
    CHECK_THAT(e, Contains("found 8 bytes (written by a double build)"));
  }
  {  // another scene: a structure of another name
    auto s2 = scenes::impact_block<double>();
    s2.structure(0).name = "wall";
    CHECK_THAT(load_error(s2, good), Contains("name: expected 'wall', found 'plate'"));
  }
  {  // another integrator
    auto lf = scenes::impact_block<double, Leapfrog>();
    std::string e;
    try {
      lf.restore_checkpoint(good, "v.ickp");
    } catch (const FormatError& x) {
      e = x.what();
    }
    CHECK_THAT(e, Contains("integrator: expected leapfrog, found 'velocity_verlet'"));
  }
  {  // another skin
    auto s3 = scenes::impact_block<double>();
    s3.options().skin = 0.001;
    CHECK_THAT(load_error(s3, good), Contains("Verlet skin"));
  }
  CHECK_THROWS_AS(other.load_checkpoint(out_dir() / "does_not_exist.ickp"), FormatError);
  // every failed load left the simulation untouched
  CHECK(other.state_hash() == h1);
  CHECK(sim.state_hash() == h0);
  other.restore_checkpoint(good);
  CHECK(other.state_hash() == h0);
}

TEST_CASE("checkpoint: a version-3 file (no carried_in in the ledger) still restarts bitwise",
          "[unit][checkpoint]") {
  auto sim = scenes::impact_block<double>();
  const double dt = impact_dt<double, VelocityVerlet>();
  sim.run(250, dt);
  // every bond its own section, as versions 3 and 4 stored it (the same values: the same run)
  auto& bs = sim.bonds();
  REQUIRE(!bs.per_bond_section());
  bs.rbar.setConstant(bs.size(), bs.shared[0]);
  bs.knbar.setConstant(bs.size(), bs.shared[1]);
  bs.ksbar.setConstant(bs.size(), bs.shared[2]);
  // the file rewritten as version 3 wrote it: the BOND section without the bond state's
  // scalar size (a u32 after the bond count) and without the shared section (a u64 count, then
  // 3 doubles, at its end), the META section ending with the ledger's eight
  // running sums (a u64 count, then the doubles), the header saying 3
  Layout l(sim.checkpoint_bytes());
  REQUIRE(l.secs[2].head == "BOND");
  {
    auto& bond = l.secs[2].payload;
    std::uint64_t c = 0;
    std::memcpy(&c, bond.data() + bond.size() - 8 - 3 * 8, 8);
    REQUIRE(c == 3);
    bond.resize(bond.size() - 8 - 3 * 8);
    std::uint32_t sb = 0;
    std::memcpy(&sb, bond.data() + 8, 4);
    REQUIRE(sb == 8);
    bond.erase(8, 4);
  }
  REQUIRE(l.secs[0].head == "META");
  auto& meta = l.secs[0].payload;
  const std::size_t at = meta.size() - 8 - 9 * 8;
  std::uint64_t count = 0;
  std::memcpy(&count, meta.data() + at, 8);
  REQUIRE(count == 9);
  double carried = 1;
  std::memcpy(&carried, meta.data() + meta.size() - 8, 8);
  REQUIRE(carried == 0);
  count = 8;
  std::memcpy(meta.data() + at, &count, 8);
  meta.resize(meta.size() - 8);
  l.header[8] = static_cast<char>(3);
  const std::uint64_t sum = io::ckpt::fnv1a(l.header.data(), 24);
  std::memcpy(l.header.data() + 24, &sum, 8);
  auto other = scenes::impact_block<double>();
  other.restore_checkpoint(l.seal(), "v3.ickp");
  CHECK(other.state_hash() == sim.state_hash());
  CHECK(other.energy().carried_in == 0);
  sim.run(100, dt);
  other.run(100, dt);
  CHECK(other.state_hash() == sim.state_hash());
}

TEST_CASE("checkpoint fuzz: thousands of corruptions never crash, hang or over-allocate",
          "[unit][checkpoint][fuzz]") {
  // A small crushed block (27 spheres) keeps each load cheap; the file has every section
  // filled: bonds broken and intact, contacts with histories, cracks, both plates.
  scenes::ImpactSpec sp;
  sp.n = 3;
  auto sim = scenes::crushed_block<double>(sp);
  const double dt = impact_dt<double, VelocityVerlet>();
  while (sim.steps() < 2000 && (sim.cracks().size() < 5 || sim.active_contacts() < 3)) sim.step(dt);
  REQUIRE(sim.cracks().size() >= 5);
  REQUIRE(sim.active_contacts() >= 3);
  const std::string good = sim.checkpoint_bytes();
  const Layout lay(good);
  REQUIRE(lay.secs.size() == 7);
  REQUIRE(lay.seal() == good);

  Rng rng(2024);
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng.next() % n); };
  auto target = scenes::crushed_block<double>(sp);
  const auto h_target = target.state_hash();
  int refused = 0, loaded = 0, stepped = 0;
  // (a) raw corruptions: byte flips, truncations, insertions, deletions, duplications
  for (int k = 0; k < 2000; ++k) {
    std::string f = good;
    switch (k % 5) {
      case 0:
        for (std::size_t c = 0, m = 1 + pick(8); c < m; ++c)
          f[pick(f.size())] ^= static_cast<char>(1 + pick(255));
        break;
      case 1:
        f.resize(pick(f.size()));
        break;
      case 2:
        f.insert(pick(f.size() + 1), std::string(1 + pick(16), static_cast<char>(pick(256))));
        break;
      case 3: {
        const std::size_t a = pick(f.size());
        f.erase(a, 1 + pick(64));
        break;
      }
      default: {
        const std::size_t a = pick(f.size());
        f.insert(pick(f.size()), f.substr(a, 1 + pick(32)));
        break;
      }
    }
    try {
      target.restore_checkpoint(f, "fuzz");
      ++loaded;
    } catch (const FormatError&) {
      ++refused;
    }
  }
  // a 64-bit checksum on every section and the header: no raw corruption gets through
  CHECK(loaded == 0);
  CHECK(target.state_hash() == h_target);
  // (b) corruptions behind valid checksums (resealed): the structural checks alone stand
  // between the bytes and the simulation; what loads must also step without a memory error
  int sealed_refused = 0, sealed_loaded = 0;
  for (int k = 0; k < 3000; ++k) {
    Layout l = lay;
    auto& s = l.secs[pick(l.secs.size() - 1)];  // not the END section (its count is checked)
    if (s.payload.empty()) continue;
    switch (k % 4) {
      case 0:
        for (std::size_t c = 0, m = 1 + pick(4); c < m; ++c)
          s.payload[pick(s.payload.size())] ^= static_cast<char>(1 << pick(8));
        break;
      case 1: {  // a count or index word set to an extreme value
        const std::size_t a = pick(s.payload.size() / 4) * 4;
        const std::uint32_t vals[4] = {0xffffffffu, 0x7fffffffu, 0x80000000u, 0};
        const std::uint32_t v = vals[pick(4)];
        std::memcpy(s.payload.data() + a, &v, std::min<std::size_t>(4, s.payload.size() - a));
        break;
      }
      case 2:
        s.payload.resize(pick(s.payload.size()));
        break;
      default:
        s.payload.insert(pick(s.payload.size() + 1), std::string(1 + pick(24), '\x01'));
        break;
    }
    try {
      target.restore_checkpoint(l.seal(), "fuzz");
      ++sealed_loaded;
    } catch (const FormatError&) {
      ++sealed_refused;
      continue;
    }
    try {
      target.run(3, dt);
      ++stepped;
    } catch (const SimulationError&) {  // e.g. the guard refuses a corrupted stiffness
    } catch (const InputError&) {
    }
  }
  WARN("fuzz: raw " << refused << " refused, " << loaded << " loaded; resealed " << sealed_refused
                    << " refused, " << sealed_loaded << " loaded (" << stepped
                    << " stepped 3 steps)");
  CHECK(refused == 2000);
  CHECK(sealed_refused > 1000);  // most structural damage is caught
  CHECK(sealed_loaded > 0);      // bit flips in values load (no checksum to catch them)
  // the reader is still fine after all that
  target.restore_checkpoint(good);
  CHECK(target.state_hash() == sim.state_hash());
}
