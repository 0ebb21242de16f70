#include "sph/distributed/slab_decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace sph::distributed {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint64_t kSign = std::uint64_t{1} << 63;

/// A finite double's place in the order of all doubles (monotone) and back.
std::uint64_t key(double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return (u & kSign) ? ~u : (u | kSign);
}
double value(std::uint64_t k) {
  const std::uint64_t u = (k & kSign) ? (k & ~kSign) : ~k;
  double d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}

/// The counting algorithm, over any notion of "all coordinates":
///   total             the number of coordinates
///   range(lo, hi)     their minimum and maximum
///   below(v, out)     out[k] = how many are < v[k]
///   gap(b, lo, hi)    lo[k] = the largest below b[k], hi[k] = the smallest at or above b[k] (+-inf if none)
template <class Range, class Below, class Gap>
std::vector<double> count_cuts(int parts, std::int64_t total, Range range, Below below, Gap gap) {
  const std::size_t k = parts > 1 ? static_cast<std::size_t>(parts - 1) : 0;
  if (k == 0) return {};
  double cmin = 0, cmax = 0;
  range(cmin, cmax);
  if (total == 0 || !(cmin <= cmax)) return std::vector<double>(k, 0.0);
  std::vector<std::int64_t> target(k);
  for (std::size_t i = 0; i < k; ++i)
    target[i] = (static_cast<std::int64_t>(i + 1) * total + parts / 2) / parts;
  // Bisection for the plane of coordinates where the count below first reaches the target:
  // count(< lo) < target <= count(< hi), until lo and hi are adjacent doubles. It bisects the
  // doubles' order (key()), not their values, so it ends within 64 rounds.
  std::vector<std::uint64_t> lo(k, key(cmin)), hi(k, key(std::nextafter(cmax, kInf)));
  std::vector<double> mid(k);
  std::vector<std::int64_t> count_lo(k, 0), count_hi(k, total), count_mid(k);
  for (int round = 0; round < 70; ++round) {
    bool open = false;
    for (std::size_t i = 0; i < k; ++i) {
      if (hi[i] - lo[i] > 1) open = true;
      mid[i] = value(lo[i] + (hi[i] - lo[i]) / 2);
    }
    if (!open) break;  // the same on every rank: the counts are global
    below(mid, count_mid);
    for (std::size_t i = 0; i < k; ++i) {
      if (hi[i] - lo[i] <= 1) continue;
      const std::uint64_t m = lo[i] + (hi[i] - lo[i]) / 2;
      if (count_mid[i] >= target[i]) {
        hi[i] = m;
        count_hi[i] = count_mid[i];
      } else {
        lo[i] = m;
        count_lo[i] = count_mid[i];
      }
    }
  }
  // The plane at lo holds count_hi - count_lo coordinates: it goes to the side that leaves the
  // count below nearest to the target (ties: up). The boundary b: coordinates < b are below.
  std::vector<double> boundary(k), below_max(k), above_min(k);
  for (std::size_t i = 0; i < k; ++i)
    boundary[i] = value(target[i] - count_lo[i] <= count_hi[i] - target[i] ? lo[i] : hi[i]);
  gap(boundary, below_max, above_min);
  std::vector<double> cuts(k);
  for (std::size_t i = 0; i < k; ++i) {
    const double a = below_max[i], b = above_min[i];
    double c = boundary[i];
    if (std::isfinite(a) && std::isfinite(b)) {
      const double m = 0.5 * (a + b);
      if (a < m && m <= b) c = m;
    }
    cuts[i] = c;
  }
  // Cuts are ascending by construction (targets are); keep them so against round-off.
  for (std::size_t i = 1; i < k; ++i) cuts[i] = std::max(cuts[i], cuts[i - 1]);
  return cuts;
}

struct SortedCoordinates {
  std::vector<double> c;
  explicit SortedCoordinates(const std::vector<double>& v) : c(v) {
    c.erase(std::remove_if(c.begin(), c.end(), [](double x) { return std::isnan(x); }), c.end());
    std::sort(c.begin(), c.end());
  }
  std::int64_t below(double v) const {
    return static_cast<std::int64_t>(std::lower_bound(c.begin(), c.end(), v) - c.begin());
  }
  double max_below(double v) const {
    const auto it = std::lower_bound(c.begin(), c.end(), v);
    return it == c.begin() ? -kInf : *(it - 1);
  }
  double min_at_or_above(double v) const {
    const auto it = std::lower_bound(c.begin(), c.end(), v);
    return it == c.end() ? kInf : *it;
  }
};

}  // namespace

int SlabDecomposition::owner(double c) const {
  if (std::isnan(c)) return 0;
  return static_cast<int>(std::upper_bound(cuts.begin(), cuts.end(), c) - cuts.begin());
}

int longest_horizontal_axis(const Scene& scene) {
  return scene.domain.bed_size_m[1] > scene.domain.bed_size_m[0] ? 1 : 0;
}

std::vector<double> cuts_by_count(const std::vector<double>& coordinates, int parts) {
  const SortedCoordinates s(coordinates);
  return count_cuts(
      parts, static_cast<std::int64_t>(s.c.size()),
      [&](double& lo, double& hi) {
        lo = s.c.empty() ? 0.0 : s.c.front();
        hi = s.c.empty() ? 0.0 : s.c.back();
      },
      [&](const std::vector<double>& v, std::vector<std::int64_t>& out) {
        for (std::size_t i = 0; i < v.size(); ++i) out[i] = s.below(v[i]);
      },
      [&](const std::vector<double>& b, std::vector<double>& lo, std::vector<double>& hi) {
        for (std::size_t i = 0; i < b.size(); ++i) {
          lo[i] = s.max_below(b[i]);
          hi[i] = s.min_at_or_above(b[i]);
        }
      });
}

std::vector<double> cuts_by_count(MPI_Comm comm, const std::vector<double>& coordinates, int parts) {
  const SortedCoordinates s(coordinates);
  std::int64_t total = static_cast<std::int64_t>(s.c.size());
  MPI_Allreduce(MPI_IN_PLACE, &total, 1, MPI_INT64_T, MPI_SUM, comm);
  return count_cuts(
      parts, total,
      [&](double& lo, double& hi) {
        double r[2] = {s.c.empty() ? -kInf : -s.c.front(), s.c.empty() ? -kInf : s.c.back()};
        MPI_Allreduce(MPI_IN_PLACE, r, 2, MPI_DOUBLE, MPI_MAX, comm);
        lo = -r[0];
        hi = r[1];
      },
      [&](const std::vector<double>& v, std::vector<std::int64_t>& out) {
        for (std::size_t i = 0; i < v.size(); ++i) out[i] = s.below(v[i]);
        MPI_Allreduce(MPI_IN_PLACE, out.data(), static_cast<int>(out.size()), MPI_INT64_T, MPI_SUM, comm);
      },
      [&](const std::vector<double>& b, std::vector<double>& lo, std::vector<double>& hi) {
        const std::size_t k = b.size();
        std::vector<double> r(2 * k);
        for (std::size_t i = 0; i < k; ++i) {
          r[i] = s.max_below(b[i]);
          r[k + i] = -s.min_at_or_above(b[i]);
        }
        MPI_Allreduce(MPI_IN_PLACE, r.data(), static_cast<int>(r.size()), MPI_DOUBLE, MPI_MAX, comm);
        for (std::size_t i = 0; i < k; ++i) {
          lo[i] = r[i];
          hi[i] = -r[k + i];
        }
      });
}

}  // namespace sph::distributed
