#include "sph/distributed/mpi_domain.hpp"

#include <algorithm>
#include <climits>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "sph/distributed/mpi_session.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "sph/run/engine_state.hpp"

namespace sph::distributed {

namespace {

using reference::CpuEngine;
using reference::HaloStage;

constexpr int kTagMigrate = 101, kTagHalo = 102, kTagRefresh = 103;

template <class V>
using value_of = typename std::decay_t<V>::value_type;

/// Bytes of one particle record of the fields `visit` lists (visit(f) calls f(name, vector&)).
template <class Visit>
std::size_t record_bytes(Visit&& visit) {
  std::size_t b = 0;
  visit([&](const char*, auto& v) { b += sizeof(value_of<decltype(v)>); });
  return b;
}

/// Records of particles `indices`, one after the other (field after field within a record).
template <class Visit>
void pack(Visit&& visit, const std::vector<std::uint32_t>& indices, std::size_t record, unsigned char* out) {
  std::size_t offset = 0;
  visit([&](const char*, auto& v) {
    using T = value_of<decltype(v)>;
    for (std::size_t k = 0; k < indices.size(); ++k) std::memcpy(out + k * record + offset, &v[indices[k]], sizeof(T));
    offset += sizeof(T);
  });
}

/// `count` records into slots first .. first + count.
template <class Visit>
void unpack(Visit&& visit, const unsigned char* in, std::size_t count, std::size_t record, std::size_t first) {
  std::size_t offset = 0;
  visit([&](const char*, auto& v) {
    using T = value_of<decltype(v)>;
    for (std::size_t k = 0; k < count; ++k) std::memcpy(&v[first + k], in + k * record + offset, sizeof(T));
    offset += sizeof(T);
  });
}

int message_size(std::size_t bytes) {
  if (bytes > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error("sph-mpi: a message between two ranks exceeds 2 GiB (use more ranks)");
  return static_cast<int>(bytes);
}

/// A point-to-point exchange of particle records between the ranks that have something for each
/// other: post() packs and sends (the send buffers are copies: the arrays may change before
/// finish()), finish() waits and unpacks into the given slots.
class RecordExchange {
 public:
  template <class Visit>
  void post(MPI_Comm comm, int tag, Visit&& visit, const std::vector<std::vector<std::uint32_t>>& send,
            const std::vector<std::size_t>& receive_counts) {
    record_ = record_bytes(visit);
    const std::size_t ranks = send.size();
    in_.assign(ranks, {});
    out_.assign(ranks, {});
    counts_ = receive_counts;
    for (std::size_t s = 0; s < ranks; ++s) {
      if (counts_[s] == 0) continue;
      in_[s].resize(counts_[s] * record_);
      requests_.emplace_back();
      MPI_Irecv(in_[s].data(), message_size(in_[s].size()), MPI_BYTE, static_cast<int>(s), tag, comm,
                &requests_.back());
    }
    for (std::size_t s = 0; s < ranks; ++s) {
      if (send[s].empty()) continue;
      out_[s].resize(send[s].size() * record_);
      pack(visit, send[s], record_, out_[s].data());
      requests_.emplace_back();
      MPI_Isend(out_[s].data(), message_size(out_[s].size()), MPI_BYTE, static_cast<int>(s), tag, comm,
                &requests_.back());
    }
  }
  template <class Visit>
  void finish(Visit&& visit, const std::vector<std::size_t>& first_slot) {
    MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
    requests_.clear();
    for (std::size_t s = 0; s < in_.size(); ++s)
      if (counts_[s] > 0) unpack(visit, in_[s].data(), counts_[s], record_, first_slot[s]);
  }

 private:
  std::size_t record_ = 0;
  std::vector<std::vector<unsigned char>> in_, out_;
  std::vector<std::size_t> counts_;
  std::vector<MPI_Request> requests_;
};

/// receive[s] = what rank s sends here, from send[s'] = what this rank sends to s'.
std::vector<std::size_t> exchange_counts(MPI_Comm comm, const std::vector<std::vector<std::uint32_t>>& send) {
  const std::size_t ranks = send.size();
  std::vector<std::int64_t> out(ranks), in(ranks);
  for (std::size_t s = 0; s < ranks; ++s) out[s] = static_cast<std::int64_t>(send[s].size());
  MPI_Alltoall(out.data(), 1, MPI_INT64_T, in.data(), 1, MPI_INT64_T, comm);
  std::vector<std::size_t> r(ranks);
  for (std::size_t s = 0; s < ranks; ++s) r[s] = static_cast<std::size_t>(in[s]);
  return r;
}

const std::vector<double>& axis_coordinates(const ParticleSet& p, int axis) { return axis == 0 ? p.x : p.y; }

/// The slab coordinate of the first n particles of a subdomain: the CPU engine's owned
/// particles, or a GPU engine's host copy (gpu_domain.hpp).
std::vector<double> slab_coordinates(const CpuEngine& engine, int axis, std::size_t n) {
  const std::vector<double>& c = axis_coordinates(engine.particles(), axis);
  return {c.begin(), c.begin() + static_cast<std::ptrdiff_t>(n)};
}
template <class Real>
std::vector<double> slab_coordinates(const solver::GpuHostParticles<Real>& particles, int axis, std::size_t n) {
  std::vector<double> c(n);
  for (std::size_t i = 0; i < n; ++i) c[i] = particles.coordinate(i, axis);
  return c;
}

// ---- StateRecord as bytes (a checkpoint part travelling to rank 0) ----

class Bytes {
 public:
  std::vector<unsigned char> data;
  void put(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    data.insert(data.end(), c, c + n);
  }
  void u64(std::uint64_t v) { put(&v, sizeof v); }
  void text(const std::string& t) {
    u64(t.size());
    put(t.data(), t.size());
  }
};

class Reader {
 public:
  Reader(const unsigned char* p, std::size_t n) : p_(p), end_(p + n) {}
  void get(void* out, std::size_t n) {
    if (static_cast<std::size_t>(end_ - p_) < n) throw std::runtime_error("sph-mpi: a checkpoint part is truncated");
    std::memcpy(out, p_, n);
    p_ += n;
  }
  std::uint64_t u64() {
    std::uint64_t v;
    get(&v, sizeof v);
    return v;
  }
  std::string text() {
    std::string t(u64(), '\0');
    get(t.data(), t.size());
    return t;
  }

 private:
  const unsigned char* p_;
  const unsigned char* end_;
};

std::vector<unsigned char> serialise(const StateRecord& r) {
  Bytes b;
  b.u64(r.reals.size());
  for (const auto& [k, v] : r.reals) {
    b.text(k);
    b.put(&v, sizeof v);
  }
  b.u64(r.integers.size());
  for (const auto& [k, v] : r.integers) {
    b.text(k);
    b.put(&v, sizeof v);
  }
  b.u64(r.texts.size());
  for (const auto& [k, v] : r.texts) {
    b.text(k);
    b.text(v);
  }
  b.u64(r.arrays.size());
  for (const auto& [k, a] : r.arrays) {
    b.text(k);
    const auto type = static_cast<std::uint8_t>(a.type);
    b.put(&type, 1);
    b.u64(a.rows);
    b.u64(a.columns);
    b.u64(a.bytes.size());
    b.put(a.bytes.data(), a.bytes.size());
  }
  return std::move(b.data);
}

/// Adds the entries of `bytes` to `out`, each name prefixed.
void deserialise(const unsigned char* p, std::size_t n, const std::string& prefix, StateRecord& out) {
  Reader r(p, n);
  for (std::uint64_t i = 0, c = r.u64(); i < c; ++i) {
    const std::string k = r.text();
    double v;
    r.get(&v, sizeof v);
    out.reals[prefix + k] = v;
  }
  for (std::uint64_t i = 0, c = r.u64(); i < c; ++i) {
    const std::string k = r.text();
    std::int64_t v;
    r.get(&v, sizeof v);
    out.integers[prefix + k] = v;
  }
  for (std::uint64_t i = 0, c = r.u64(); i < c; ++i) {
    const std::string k = r.text();
    out.texts[prefix + k] = r.text();
  }
  for (std::uint64_t i = 0, c = r.u64(); i < c; ++i) {
    const std::string k = r.text();
    StateArray a;
    std::uint8_t type;
    r.get(&type, 1);
    a.type = static_cast<StateType>(type);
    a.rows = r.u64();
    a.columns = r.u64();
    a.bytes.resize(r.u64());
    r.get(a.bytes.data(), a.bytes.size());
    out.arrays[prefix + k] = std::move(a);
  }
}

std::string rank_prefix(int rank) { return "rank" + std::to_string(rank) + "."; }

}  // namespace

MpiDomain::MpiDomain(MPI_Comm comm, SlabDecomposition slabs, DecompositionOptions options)
    : comm_(comm), slabs_(std::move(slabs)), options_(options) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  if (slabs_.parts() != size_)
    throw std::invalid_argument("MpiDomain: " + std::to_string(slabs_.parts()) + " slabs for " +
                                std::to_string(size_) + " ranks");
  send_lists_.assign(static_cast<std::size_t>(size_), {});
  recv_counts_.assign(static_cast<std::size_t>(size_), 0);
  recv_first_.assign(static_cast<std::size_t>(size_), 0);
}

SlabDecomposition MpiDomain::initial(const ParticleSet& all, int axis, int parts) {
  SlabDecomposition d;
  d.axis = axis;
  d.cuts = cuts_by_count(axis_coordinates(all, axis), parts);
  return d;
}

ParticleSet MpiDomain::take_slab(const ParticleSet& all, const SlabDecomposition& slabs, int rank) {
  const std::vector<double>& c = axis_coordinates(all, slabs.axis);
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (slabs.owner(c[i]) == rank) mine.push_back(i);
  ParticleSet out;
  out.resize(mine.size());
  ParticleSet& o = out;
  const ParticleSet& a = all;
  auto copy = [&mine](auto& to, const auto& from) {
    for (std::size_t k = 0; k < mine.size(); ++k) to[k] = from[mine[k]];
  };
  copy(o.x, a.x); copy(o.y, a.y); copy(o.z, a.z); copy(o.vx, a.vx); copy(o.vy, a.vy); copy(o.vz, a.vz);
  copy(o.mass, a.mass); copy(o.density, a.density);
  copy(o.sxx, a.sxx); copy(o.syy, a.syy); copy(o.szz, a.szz); copy(o.sxy, a.sxy); copy(o.syz, a.syz); copy(o.sxz, a.sxz);
  copy(o.plastic_strain, a.plastic_strain); copy(o.kind, a.kind); copy(o.body_id, a.body_id); copy(o.id, a.id);
  copy(o.body_rx, a.body_rx); copy(o.body_ry, a.body_ry); copy(o.body_rz, a.body_rz);
  return out;
}

void MpiDomain::sum(double* values, std::size_t k) { sum_in_rank_order(comm_, values, k); }

void MpiDomain::max(double* values, std::size_t k) { max_over_ranks(comm_, values, k); }

std::size_t MpiDomain::global_particle_count(std::size_t owned) {
  std::int64_t n = static_cast<std::int64_t>(owned);
  MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_INT64_T, MPI_SUM, comm_);
  return static_cast<std::size_t>(n);
}

double MpiDomain::imbalance() const {
  if (owned_counts_.empty()) return 0.0;
  double total = 0, most = 0;
  for (std::int64_t c : owned_counts_) {
    total += static_cast<double>(c);
    most = std::max(most, static_cast<double>(c));
  }
  return total > 0 ? most / (total / static_cast<double>(owned_counts_.size())) - 1.0 : 0.0;
}

void MpiDomain::migrate(CpuEngine& engine) { migrate_particles(engine); }

void MpiDomain::build_halo(CpuEngine& engine) { build_halo_of(engine); }

void MpiDomain::redistribute(solver::GpuHostParticles<float>& particles) {
  migrate_particles(particles);
  build_halo_of(particles);
}

void MpiDomain::redistribute(solver::GpuHostParticles<double>& particles) {
  migrate_particles(particles);
  build_halo_of(particles);
}

template <class Subdomain>
void MpiDomain::migrate_particles(Subdomain& engine) {
  const std::size_t n = engine.owned_count();
  const std::size_t ranks = static_cast<std::size_t>(size_);
  std::vector<int> destination(n);
  const std::vector<double> c = slab_coordinates(engine, slabs_.axis, n);
  auto assign = [&] {
    std::vector<std::int64_t> counts(ranks, 0);
    for (std::size_t i = 0; i < n; ++i) {
      destination[i] = slabs_.owner(c[i]);
      ++counts[static_cast<std::size_t>(destination[i])];
    }
    MPI_Allreduce(MPI_IN_PLACE, counts.data(), size_, MPI_INT64_T, MPI_SUM, comm_);
    owned_counts_ = counts;  // after this migration
  };
  assign();
  ++stats_.builds;
  const bool periodic = options_.rebalance_every_builds > 0 && stats_.builds % options_.rebalance_every_builds == 0;
  if (size_ > 1 && (imbalance() > balanced_imbalance_ + options_.rebalance_threshold || periodic)) {
    slabs_.cuts = cuts_by_count(comm_, c, size_);
    ++stats_.rebalances;
    assign();
    balanced_imbalance_ = imbalance();
  }
  std::vector<std::vector<std::uint32_t>> send(ranks);
  std::vector<std::uint32_t> keep;
  keep.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (destination[i] == rank_)
      keep.push_back(static_cast<std::uint32_t>(i));
    else
      send[static_cast<std::size_t>(destination[i])].push_back(static_cast<std::uint32_t>(i));
  }
  const std::vector<std::size_t> receive = exchange_counts(comm_, send);
  auto all_fields = [&engine](auto&& f) { engine.for_each_particle_field(f); };
  RecordExchange x;
  x.post(comm_, kTagMigrate, all_fields, send, receive);
  // The particles that stay keep their order, then come the arrivals by source rank.
  if (keep.size() != n)
    engine.for_each_particle_field([&keep](const char*, auto& v) {
      for (std::size_t k = 0; k < keep.size(); ++k) v[k] = v[keep[k]];
    });
  std::vector<std::size_t> first(ranks, 0);
  std::size_t total = keep.size();
  for (std::size_t s = 0; s < ranks; ++s) {
    first[s] = total;
    total += receive[s];
  }
  engine.resize_particles(total, total);
  x.finish(all_fields, first);
  stats_.migrated_out += static_cast<std::int64_t>(n - keep.size());
}

template <class Subdomain>
void MpiDomain::build_halo_of(Subdomain& engine) {
  const std::size_t n = engine.owned_count();
  const std::size_t ranks = static_cast<std::size_t>(size_);
  const double w = engine.search_radius();
  const std::vector<double> c = slab_coordinates(engine, slabs_.axis, n);
  for (auto& l : send_lists_) l.clear();
  // Rank s needs particle i if i is within w of its slab: s in [owner(c - w), owner(c + w)].
  for (std::size_t i = 0; i < n; ++i) {
    const int s0 = slabs_.owner(c[i] - w), s1 = slabs_.owner(c[i] + w);
    for (int s = s0; s <= s1; ++s)
      if (s != rank_) send_lists_[static_cast<std::size_t>(s)].push_back(static_cast<std::uint32_t>(i));
  }
  recv_counts_ = exchange_counts(comm_, send_lists_);
  std::size_t total = n;
  for (std::size_t s = 0; s < ranks; ++s) {
    recv_first_[s] = total;
    total += recv_counts_[s];
  }
  engine.resize_particles(total, n);
  auto all_fields = [&engine](auto&& f) { engine.for_each_particle_field(f); };
  RecordExchange x;
  x.post(comm_, kTagHalo, all_fields, send_lists_, recv_counts_);
  x.finish(all_fields, recv_first_);
  stats_.ghosts = static_cast<std::int64_t>(total - n);
  stats_.max_ghosts = std::max(stats_.max_ghosts, stats_.ghosts);
}

void MpiDomain::refresh(CpuEngine& engine, HaloStage stage) {
  auto fields = [&engine, stage](auto&& f) { engine.for_each_halo_field(stage, f); };
  RecordExchange x;
  x.post(comm_, kTagRefresh, fields, send_lists_, recv_counts_);
  x.finish(fields, recv_first_);
  ++stats_.halo_refreshes;
}

std::vector<std::uint32_t> MpiDomain::halo_send_indices() const {
  std::vector<std::uint32_t> all;
  for (const auto& l : send_lists_) all.insert(all.end(), l.begin(), l.end());
  return all;
}

std::size_t MpiDomain::ghost_count() const {
  std::size_t g = 0;
  for (std::size_t c : recv_counts_) g += c;
  return g;
}

void MpiDomain::exchange_halo(const unsigned char* sent, std::size_t record_bytes, unsigned char* received) {
  std::vector<MPI_Request> requests;
  std::size_t at = 0;
  for (std::size_t s = 0; s < recv_counts_.size(); ++s) {
    if (recv_counts_[s] > 0) {
      requests.emplace_back();
      MPI_Irecv(received + at, message_size(recv_counts_[s] * record_bytes), MPI_BYTE, static_cast<int>(s), kTagRefresh,
                comm_, &requests.back());
    }
    at += recv_counts_[s] * record_bytes;
  }
  at = 0;
  for (std::size_t s = 0; s < send_lists_.size(); ++s) {
    if (!send_lists_[s].empty()) {
      requests.emplace_back();
      MPI_Isend(sent + at, message_size(send_lists_[s].size() * record_bytes), MPI_BYTE, static_cast<int>(s),
                kTagRefresh, comm_, &requests.back());
    }
    at += send_lists_[s].size() * record_bytes;
  }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  ++stats_.halo_refreshes;
}

void MpiDomain::gather_state(const StateRecord& local, StateRecord& gathered) {
  StateRecord mine = local;
  mine.set_integer("domain_axis", slabs_.axis);
  mine.set_array("domain_cuts", slabs_.cuts);
  std::vector<std::int64_t> send_counts, receive_counts(recv_counts_.begin(), recv_counts_.end());
  std::vector<std::uint32_t> send_indices;
  for (const auto& l : send_lists_) {
    send_counts.push_back(static_cast<std::int64_t>(l.size()));
    send_indices.insert(send_indices.end(), l.begin(), l.end());
  }
  mine.set_array("domain_halo_send_counts", send_counts);
  mine.set_array("domain_halo_send_indices", send_indices);
  mine.set_array("domain_halo_receive_counts", receive_counts);
  mine.set_array("domain_owned_counts", owned_counts_);
  mine.set_integer("domain_builds", stats_.builds);
  mine.set_integer("domain_rebalances", stats_.rebalances);
  mine.set_integer("domain_migrated_out", stats_.migrated_out);
  mine.set_integer("domain_ghosts", stats_.ghosts);
  mine.set_integer("domain_max_ghosts", stats_.max_ghosts);
  mine.set_integer("domain_halo_refreshes", stats_.halo_refreshes);
  mine.set_real("domain_balanced_imbalance", balanced_imbalance_);
  const std::vector<unsigned char> bytes = serialise(mine);
  // Sizes on every rank, so that every rank refuses alike a part too large for one message.
  const std::vector<std::int64_t> sizes = all_gather(comm_, static_cast<std::int64_t>(bytes.size()));
  std::int64_t total = 0;
  for (std::int64_t n : sizes) total += n;
  if (total > INT_MAX)
    throw std::runtime_error("sph-mpi: the checkpoint (" + std::to_string(total) +
                             " bytes) exceeds what one gather to rank 0 takes (2 GiB)");
  std::vector<int> counts(sizes.begin(), sizes.end()), offsets(counts.size(), 0);
  for (std::size_t r = 1; r < counts.size(); ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<unsigned char> all(rank_ == 0 ? static_cast<std::size_t>(total) : 0);
  MPI_Gatherv(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, all.data(), counts.data(), offsets.data(),
              MPI_BYTE, 0, comm_);
  if (rank_ != 0) return;
  for (int r = 0; r < size_; ++r)
    deserialise(all.data() + offsets[static_cast<std::size_t>(r)], static_cast<std::size_t>(counts[static_cast<std::size_t>(r)]),
                rank_prefix(r), gathered);
  gathered.set_integer("ranks", size_);
}

StateRecord MpiDomain::scatter_state(const StateRecord& gathered) {
  const std::int64_t ranks = gathered.integer("ranks");
  if (ranks != size_)
    throw std::runtime_error("cannot restore the engine state from " + gathered.source + ": it was saved by " +
                             std::to_string(ranks) + " MPI ranks, this run has " + std::to_string(size_) +
                             "; continue it with mpirun -np " + std::to_string(ranks));
  const std::string prefix = rank_prefix(rank_);
  StateRecord r;
  r.source = gathered.source + " (rank " + std::to_string(rank_) + ")";
  auto take = [&prefix](const auto& from, auto& to) {
    for (auto it = from.lower_bound(prefix); it != from.end() && it->first.compare(0, prefix.size(), prefix) == 0; ++it)
      to[it->first.substr(prefix.size())] = it->second;
  };
  take(gathered.reals, r.reals);
  take(gathered.integers, r.integers);
  take(gathered.texts, r.texts);
  take(gathered.arrays, r.arrays);
  // The domain's own state; read all of it before changing anything.
  const std::size_t ranks_u = static_cast<std::size_t>(size_);
  const int axis = static_cast<int>(r.integer("domain_axis"));
  const std::vector<double> cuts = r.array<double>("domain_cuts", ranks_u - 1);
  const std::vector<std::int64_t> send_counts = r.array<std::int64_t>("domain_halo_send_counts", ranks_u);
  std::size_t sent = 0;
  for (std::int64_t c : send_counts) sent += static_cast<std::size_t>(c);
  const std::vector<std::uint32_t> send_indices = r.array<std::uint32_t>("domain_halo_send_indices", sent);
  const std::vector<std::int64_t> receive = r.array<std::int64_t>("domain_halo_receive_counts", ranks_u);
  const std::vector<std::int64_t> owned_counts = r.array<std::int64_t>("domain_owned_counts", ranks_u);
  const auto owned = static_cast<std::size_t>(r.integer("owned_count"));
  DecompositionStats st;
  st.builds = r.integer("domain_builds");
  st.rebalances = r.integer("domain_rebalances");
  st.migrated_out = r.integer("domain_migrated_out");
  st.ghosts = r.integer("domain_ghosts");
  st.max_ghosts = r.integer("domain_max_ghosts");
  st.halo_refreshes = r.integer("domain_halo_refreshes");
  const double balanced = r.real("domain_balanced_imbalance");
  slabs_.axis = axis;
  slabs_.cuts = cuts;
  std::size_t at = 0, slot = owned;
  for (std::size_t s = 0; s < ranks_u; ++s) {
    send_lists_[s].assign(send_indices.begin() + static_cast<std::ptrdiff_t>(at),
                          send_indices.begin() + static_cast<std::ptrdiff_t>(at + static_cast<std::size_t>(send_counts[s])));
    at += static_cast<std::size_t>(send_counts[s]);
    recv_counts_[s] = static_cast<std::size_t>(receive[s]);
    recv_first_[s] = slot;
    slot += recv_counts_[s];
  }
  owned_counts_ = owned_counts;
  stats_ = st;
  balanced_imbalance_ = balanced;
  return r;
}

InstabilityReport MpiDomain::agree_on_instability(const InstabilityReport& local) {
  // Bodies are the same on every rank: a body report is everyone's. Else the worst problem
  // and, among equals, the lowest generation id, wherever it is.
  std::int64_t mine[3] = {local.body >= 0 ? -1 : (local.subject.empty() ? 99 : local.problem_order),
                          local.subject.empty() ? std::numeric_limits<std::int64_t>::max() : local.particle_id,
                          static_cast<std::int64_t>(local.bad_particles)};
  std::vector<std::int64_t> all(3 * static_cast<std::size_t>(size_));
  MPI_Allgather(mine, 3, MPI_INT64_T, all.data(), 3, MPI_INT64_T, comm_);
  int chosen = 0;
  std::int64_t bad = 0;
  for (int r = 0; r < size_; ++r) {
    const std::int64_t* a = &all[3 * static_cast<std::size_t>(r)];
    const std::int64_t* b = &all[3 * static_cast<std::size_t>(chosen)];
    if (a[0] < b[0] || (a[0] == b[0] && a[1] < b[1])) chosen = r;
    bad += a[2];
  }
  InstabilityReport r = local;
  r.subject = broadcast_text(comm_, local.subject, chosen);
  r.problem = broadcast_text(comm_, local.problem, chosen);
  double numbers[6] = {local.position.x, local.position.y, local.position.z,
                       local.velocity.x, local.velocity.y, local.velocity.z};
  MPI_Bcast(numbers, 6, MPI_DOUBLE, chosen, comm_);
  std::int64_t ints[3] = {local.particle_id, local.body, local.problem_order};
  MPI_Bcast(ints, 3, MPI_INT64_T, chosen, comm_);
  r.position = {numbers[0], numbers[1], numbers[2]};
  r.velocity = {numbers[3], numbers[4], numbers[5]};
  r.particle_id = ints[0];
  r.body = static_cast<int>(ints[1]);
  r.problem_order = static_cast<int>(ints[2]);
  r.bad_particles = static_cast<std::size_t>(bad);
  r.message = describe_instability(r);
  return r;
}

namespace {

/// This rank's domain (slabs of `all`, or `slabs`) and its slab of `all`: what both engines'
/// makers start from.
std::pair<std::unique_ptr<MpiDomain>, ParticleSet> domain_and_slab(const Scene& scene, const ParticleSet& all,
                                                                   MPI_Comm comm, DecompositionOptions options,
                                                                   const SlabDecomposition* slabs) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const SlabDecomposition d =
      slabs != nullptr ? *slabs : MpiDomain::initial(all, longest_horizontal_axis(scene), size);
  return {std::make_unique<MpiDomain>(comm, d, options), MpiDomain::take_slab(all, d, rank)};
}

}  // namespace

DistributedCpuEngine make_distributed_cpu_engine(const Scene& scene, const ParticleSet& all, MPI_Comm comm,
                                                 reference::CpuEngineOptions engine_options, DecompositionOptions options,
                                                 const SlabDecomposition* slabs) {
  auto [domain, slab] = domain_and_slab(scene, all, comm, options, slabs);
  DistributedCpuEngine out;
  out.domain = std::move(domain);
  engine_options.domain = out.domain.get();
  out.engine = std::make_unique<reference::CpuEngine>(scene, std::move(slab), engine_options);
  return out;
}

DistributedGpuEngine make_distributed_gpu_engine(const Scene& scene, const ParticleSet& all, MPI_Comm comm,
                                                 solver::GpuEngineOptions engine_options, DecompositionOptions options,
                                                 const SlabDecomposition* slabs) {
  auto [domain, slab] = domain_and_slab(scene, all, comm, options, slabs);
  DistributedGpuEngine out;
  out.domain = std::move(domain);
  engine_options.domain = out.domain.get();
  engine_options.whole_run = &all;
  out.engine = solver::make_gpu_engine(scene, slab, engine_options);
  return out;
}

}  // namespace sph::distributed
