#include "surfctl/simulation/log_digest.hpp"

#include <cstdio>
#include <cstring>

namespace surfctl {

namespace {

struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  template <typename T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  // The first `cols` columns (log rows) of a field, row by row of the log.
  template <typename M>
  void field(const M& m, int cols) {
    if constexpr (M::ColsAtCompileTime == 1) {
      for (int c = 0; c < cols; ++c) value(m[c]);
    } else {
      for (int c = 0; c < cols; ++c) {
        for (int r = 0; r < m.rows(); ++r) value(m(r, c));
      }
    }
  }
};

}  // namespace

std::string LogDigest::toString() const {
  char buffer[80];
  std::snprintf(buffer, sizeof buffer, "%016llx rows=%d events=%d", static_cast<unsigned long long>(hash), rows,
                events);
  return buffer;
}

LogDigest logDigest(const Simulation& sim) {
  const SimulationLog& log = sim.log();
  const int n = log.size;
  Fnv1a d;
  // Each field's name first, so a column moved or renamed changes the digest too.
#define SURFCTL_DIGEST_FIELD(name, type, width, unit, doc) \
  if (std::strcmp(#name, "controller_us") != 0) {         \
    d.bytes(#name, sizeof #name);                          \
    d.field(log.name, n);                                  \
  }
  SURFCTL_SIMULATION_LOG_FIELDS(SURFCTL_DIGEST_FIELD)
#undef SURFCTL_DIGEST_FIELD
  for (const SimEvent& e : sim.events()) {
    const int ints[6] = {static_cast<int>(e.type), e.step, e.index, e.fatal ? 1 : 0, e.body_sphere, e.other};
    d.bytes(ints, sizeof ints);
    d.value(e.value);
    d.value(e.bound);
  }
  const long long ending[4] = {sim.finished() ? 1 : 0, sim.stopped() ? 1 : 0, sim.droppedEvents(), sim.contactStep()};
  d.bytes(ending, sizeof ending);
  d.bytes(sim.stopReason().data(), sim.stopReason().size());
  return LogDigest{d.h, n, static_cast<int>(sim.events().size())};
}

}  // namespace surfctl
