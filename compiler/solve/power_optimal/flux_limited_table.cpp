#include "solve/power_optimal/flux_limited_table.hpp"

#include "ambc/interpolation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <utility>

#include "solve/illinois_root.hpp"
#include "solve/parallel.hpp"
#include "solve/power_optimal/kkt.hpp"
#include "solve/power_optimal/power_optimal_inverse.hpp"

namespace ambc::solve {

namespace {

using Eigen::VectorXd;

constexpr double two_pi = 2 * std::numbers::pi;

using ActiveKey = std::vector<std::pair<Eigen::Index, double>>;

ActiveKey key_of(const std::vector<FluxLimit>& active) {
    ActiveKey key;
    for (const auto& a : active) key.emplace_back(a.row, a.sign);
    std::sort(key.begin(), key.end());
    return key;
}

ActiveKey minus(const ActiveKey& a, const ActiveKey& b) {
    ActiveKey out;
    std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
    return out;
}

VectorXd unit(double theta) {
    VectorXd u(2);
    u << std::cos(theta), std::sin(theta);
    return u;
}

double theta_of(double diamond) { return angle_of_diamond(std::fmod(diamond, 4.0), nullptr); }

// One direction's nodes: capacity, M vectors of set currents, and how well
// they satisfy the constrained conditions.
struct RayNodesAtCapacity {
    double capacity = 0;
    std::vector<double> values;  // m·sets + c
    double residual = 0, flux_ratio = 0;
    std::string failure;
};

}  // namespace

void index_segments(FluxLimitedTable& t) {
    auto& x = t.segment_index;
    x = {};
    for (const auto& seg : t.segments) {
        x.start.push_back(seg.start);
        x.cells_per_unit.push_back(seg.cells / (seg.end - seg.start));
        x.first_node.push_back(static_cast<std::size_t>(seg.first_node));
        x.cells.push_back(static_cast<std::size_t>(seg.cells));
    }
    if (x.start.empty()) return;
    x.bucket.resize(segment_bucket_count);
    ambc::detail::segment_buckets(x.start.data(), x.start.size(), segment_bucket_count, x.bucket.data());
}

// The runtime's look-up (ambc/interpolation.hpp), at the table's sizes.
VectorXd interpolate_flux_limited(const FluxLimitedTable& t, const VectorXd& force, bool* at_capacity, double* capacity) {
    VectorXd out(t.set_count);
    const auto sets = static_cast<std::size_t>(t.set_count), magnitudes = static_cast<std::size_t>(t.magnitudes);
    double c = 0;
    if (t.dof_count == 1) {
        c = ambc::detail::capacity_line(t.values.data(), sets, magnitudes, t.inverse_capacity.data(), force(0), out.data());
    } else {
        const auto& x = t.segment_index;
        const ambc::detail::SegmentView<double> view{x.start.data(), x.cells_per_unit.data(), x.first_node.data(),
                                                     x.cells.data(), x.bucket.data()};
        c = ambc::detail::capacity_polar(t.values.data(), sets, t.capacity.size(), magnitudes, t.inverse_capacity.data(), view,
                                         x.start.size(), x.bucket.size(), force(0), force(1), out.data());
    }
    if (capacity) *capacity = c;
    if (at_capacity) *at_capacity = force.norm() / c > 1;
    return out;
}

FluxLimitedTable build_flux_limited_table(const PowerOptimalProblem& p, const FluxMap& flux, int cells_hint,
                                          int magnitudes, double force_bound) {
    const Eigen::Index k = p.dof_count(), s = p.set_count();
    if (k != 1 && k != 2) throw PowerOptimalError("a flux-limited table needs one or two force dofs");
    if (magnitudes < 4) throw PowerOptimalError("a flux-limited table needs at least 4 magnitudes");
    // Continuation steps of force_bound/200, shortened near every event.
    constexpr int steps = 200;
    const auto trace = [&](const VectorXd& direction, const std::vector<double>& stops = {}) {
        return trace_flux_limited(p, flux, direction, force_bound, steps, stops);
    };

    // Every node of one direction: its capacity first, then the ray once
    // more, landing on |f| = C·ρ(t_m).
    const auto solve_direction = [&](const VectorXd& u, RayNodesAtCapacity& out) {
        const double first = trace(u).capacity;
        std::vector<double> stops;
        for (int m = 1; m + 1 < magnitudes; ++m)
            stops.push_back(first * flux_limited_rho(static_cast<double>(m) / (magnitudes - 1)));
        const FluxLimitedRay ray = trace(u, stops);
        // A landing that moves the currents by 1% or more is a jump (radial12_alt's
        // towards 48 deg: 18%); a smaller one (rows added and released within
        // a few newtons of each other: 1e-13 there) is left to the table check.
        const auto jump = std::find_if(ray.branch_jumps.begin(), ray.branch_jumps.end(),
                                       [](const FluxLimitedRay::BranchJump& j) { return j.relative_change >= 1e-2; });
        if (jump != ray.branch_jumps.end()) {
            // Said now: refining the angles cannot mend a jump in |f|, and
            // the table check would end in a force error, not its cause.
            out.failure = fmt::format(
                "towards {} the flux-limited currents jump by {:.3g}% at |f| = {:.6g}: the minimum-power currents "
                "within B_sat end there as a branch of minima (a row released would leave B_sat at once) and go on "
                "on another, which a table interpolating in |f| cannot follow; this stator's flux-limited inverse "
                "cannot be tabulated yet (leave 'flux_limited' off)",
                direction_text(p, u, 6), 100 * jump->relative_change, jump->magnitude);
            return;
        }
        if (ray.stop_points.size() != stops.size() || std::abs(ray.capacity - first) > 1e-6 * first) {
            out.failure = "the flux-limited map does not land on its table nodes towards " + direction_text(p, u, 6);
            return;
        }
        out.capacity = ray.capacity;
        out.values.assign(static_cast<std::size_t>(magnitudes * s), 0.0);
        const auto store = [&](int m, const VectorXd& i) { std::copy(i.data(), i.data() + s, out.values.begin() + m * s); };
        const auto note = [&](const FluxLimitedCheck& check) {
            out.residual = std::max(out.residual, check.residual);
            out.flux_ratio = std::max(out.flux_ratio, check.max_flux_ratio);
        };
        store(0, p.bias);
        for (int m = 1; m + 1 < magnitudes; ++m) {
            const auto& point = ray.stop_points[static_cast<std::size_t>(m - 1)];
            store(m, point.currents);
            note(check_flux_limited_point(p, flux, point.magnitude * u, point));
        }
        store(magnitudes - 1, ray.end.currents);
        note(check_flux_limited_point(p, flux, ray.capacity * u, ray.end));
    };

    FluxLimitedTable t;
    t.set_count = s;
    t.dof_count = k;
    t.magnitudes = magnitudes;
    const auto adopt = [&](const std::vector<const RayNodesAtCapacity*>& nodes) {
        t.capacity.clear();
        t.inverse_capacity.clear();
        t.values.clear();
        t.max_residual = t.node_flux_ratio = 0;
        for (const auto* n : nodes) {
            if (!n->failure.empty()) throw PowerOptimalError(n->failure);
            t.capacity.push_back(n->capacity);
            t.inverse_capacity.push_back(1 / n->capacity);
            t.values.insert(t.values.end(), n->values.begin(), n->values.end());
            t.max_residual = std::max(t.max_residual, n->residual);
            t.node_flux_ratio = std::max(t.node_flux_ratio, n->flux_ratio);
        }
        t.min_capacity = *std::min_element(t.capacity.begin(), t.capacity.end());
        t.max_capacity = *std::max_element(t.capacity.begin(), t.capacity.end());
    };

    // The dense check: the force of the interpolated currents against the
    // force asked for, inside the interpolated capacity and on its rim.
    constexpr int per_cell = 3;
    const auto offset = [](int q) { return (q + 0.5) / per_cell; };
    struct Check {
        double worst = 0, flux_ratio = 0;
        int count = 0;
        VectorXd at;
    };
    const auto sample = [&](const VectorXd& u, double tm, Check& c) {
        double cap = 0;
        interpolate_flux_limited(t, u, nullptr, &cap);
        const VectorXd f = cap * flux_limited_rho(tm) * u;
        const VectorXd i = interpolate_flux_limited(t, f);
        VectorXd produced(k);
        for (Eigen::Index j = 0; j < k; ++j) produced(j) = i.dot(p.Y[static_cast<std::size_t>(j)] * i);
        const double error = (produced - f).norm() / t.max_capacity;
        c.flux_ratio = std::max(c.flux_ratio, (flux.per_current * i).cwiseAbs().maxCoeff() / flux.saturation);
        ++c.count;
        if (error > c.worst || c.at.size() == 0) {
            c.worst = std::max(error, c.worst);
            c.at = f;
        }
    };
    const auto sample_ray = [&](const VectorXd& u, Check& c) {
        for (int m = 0; m + 1 < magnitudes; ++m)
            for (int q = 0; q < per_cell; ++q) sample(u, (m + offset(q)) / (magnitudes - 1), c);
        sample(u, 1.0, c);
    };
    const auto finish = [&](const Check& c) {
        t.max_force_error = c.worst;
        t.sample_flux_ratio = c.flux_ratio;
        t.interpolation_samples = c.count;
        if (c.worst <= table_force_tolerance) return;
        throw PowerOptimalError(fmt::format(
            "the interpolated flux-limited table misses the requested force by {:.3g}% of its largest capacity at "
            "force {}, more than the {:.3g}% it must meet: raise 'flux_limited_magnitudes'{}",
            100 * c.worst, direction_text(p, c.at, 6), 100 * table_force_tolerance, k == 2 ? " or 'flux_limited_angles'" : ""));
    };

    if (k == 1) {
        std::array<RayNodesAtCapacity, 2> rays;
        const std::array<VectorXd, 2> directions = {VectorXd::Constant(1, 1.0), VectorXd::Constant(1, -1.0)};
        in_parallel(2, solver_threads(), [&](std::size_t d) { solve_direction(directions[d], rays[d]); });
        adopt({&rays[0], &rays[1]});
        Check c;
        for (const auto& u : directions) sample_ray(u, c);
        finish(c);
        return t;
    }

    // 1. Corners of C(θ): between samples whose capacities are held by
    //    different rows, where the rows entering reach B_sat as those leaving
    //    let go. ψ = (least slack of the entering rows) − (least slack of the
    //    leaving ones) at the capacity is continuous, positive on one side and
    //    negative on the other; Illinois finds its root.
    struct Sampled {
        FluxLimitedRay ray;
        ActiveKey key;
    };
    const auto trace_angle = [&](double theta) {
        Sampled r{trace(unit(theta)), {}};
        r.key = key_of(r.ray.end.active);
        return r;
    };
    const int samples = std::max(48, cells_hint);
    std::vector<Sampled> sampled(static_cast<std::size_t>(samples));
    in_parallel(static_cast<std::size_t>(samples), solver_threads(),
                [&](std::size_t i) { sampled[i] = trace_angle(two_pi * static_cast<double>(i) / samples); });
    const auto slack = [&](const FluxLimitedRay& ray, const ActiveKey& rows) {
        double least = std::numeric_limits<double>::infinity();
        for (const auto& [row, sign] : rows)
            least = std::min(least, 1 - flux.per_current.row(row).dot(ray.end.currents) * sign / flux.saturation);
        return least;
    };
    struct Bracket {
        double a, b;
        ActiveKey entering, leaving;
    };
    std::vector<Bracket> brackets;
    std::vector<double> corners;
    std::vector<std::pair<double, ActiveKey>> sampled_corners;  // a sample on a corner: its rows, traced already
    for (int i = 0; i < samples; ++i) {
        const auto& here = sampled[static_cast<std::size_t>(i)];
        const auto& next = sampled[static_cast<std::size_t>((i + 1) % samples)];
        if (here.key == next.key) continue;
        const double a = two_pi * i / samples, b = two_pi * (i + 1) / samples;
        ActiveKey entering = minus(next.key, here.key), leaving = minus(here.key, next.key);
        if (entering.empty()) {  // a sample on the corner holds both sets
            corners.push_back(a);
            sampled_corners.emplace_back(std::fmod(a, two_pi), here.key);
        } else if (leaving.empty()) {
            corners.push_back(b);
            sampled_corners.emplace_back(std::fmod(b, two_pi), next.key);
        } else brackets.push_back({a, b, std::move(entering), std::move(leaving)});
    }
    std::vector<double> found(brackets.size());
    in_parallel(brackets.size(), solver_threads(), [&](std::size_t index) {
        const auto& br = brackets[index];
        const auto psi = [&](double theta) {
            const auto ray = trace(unit(theta));
            return slack(ray, br.entering) - slack(ray, br.leaving);
        };
        const double fa = psi(br.a), fb = psi(br.b);
        if (!(fa * fb < 0)) {
            found[index] = std::abs(fa) < std::abs(fb) ? br.a : br.b;
            return;
        }
        // Oriented so that the value is positive at hi (a sign flip is exact).
        const double sign = fb > 0 ? 1.0 : -1.0;
        const auto r = illinois_root([&](double theta) { return sign * psi(theta); }, {br.a, br.b, sign * fa, sign * fb},
                                     40, 1e-11, [](double, double f) { return std::abs(f) < 1e-13; });
        found[index] = r.stopped ? r.last : std::abs(r.f_lo) < std::abs(r.f_hi) ? r.lo : r.hi;
    });
    corners.insert(corners.end(), found.begin(), found.end());
    for (auto& c : corners) c = std::fmod(c, two_pi);
    std::sort(corners.begin(), corners.end());
    corners.erase(std::unique(corners.begin(), corners.end(), [](double x, double y) { return y - x < 1e-7; }), corners.end());
    if (corners.size() > 1 && corners.front() + two_pi - corners.back() < 1e-7) corners.pop_back();
    std::vector<ActiveKey> corner_keys(corners.size());
    in_parallel(corners.size(), solver_threads(), [&](std::size_t i) {
        const auto known = std::find_if(sampled_corners.begin(), sampled_corners.end(),
                                        [&](const auto& sc) { return sc.first == corners[i]; });
        corner_keys[i] = known != sampled_corners.end() ? known->second : trace_angle(corners[i]).key;
    });
    for (std::size_t i = 0; i < corners.size(); ++i) {
        const double c = corners[i];
        t.corner_angles.push_back(c);
        std::string rows;
        for (const auto& [row, sign] : corner_keys[i])
            rows += (rows.empty() ? "" : ", ") + flux.names[static_cast<std::size_t>(row)];
        t.corner_active.push_back(rows);
    }

    // 2. Segments in diamond angle start at the corners and at the quadrant
    //    boundaries, where D(θ) is only once differentiable.
    std::vector<std::pair<double, bool>> starts;
    for (double c : corners) starts.emplace_back(diamond_angle(std::sin(c), std::cos(c)), true);
    for (double q = 0; q < 4; ++q)
        if (std::none_of(starts.begin(), starts.end(), [&](const auto& st) {
                const double gap = std::abs(st.first - q);
                return std::min(gap, 4 - gap) < 1e-6;
            }))
            starts.emplace_back(q, false);
    std::sort(starts.begin(), starts.end());

    // 3. Lay out, solve the nodes not solved yet, check segment by segment.
    //    A segment that misses by more than `refine_above` of the tolerance
    //    is halved: where a row starts to be held at B_sat the map has a kink,
    //    which crosses cells obliquely, and near the corners of C(θ) such
    //    kinks crowd together. Nodes are kept by diamond angle across rounds.
    constexpr double refine_above = 0.7;
    constexpr int max_rounds = 6;
    std::map<double, RayNodesAtCapacity> solved;
    for (int round = 0;; ++round) {
        t.segments.clear();
        t.node_diamond.clear();
        int node = 0;
        for (std::size_t g = 0; g < starts.size(); ++g) {
            FluxLimitedSegment seg;
            seg.start = starts[g].first;
            seg.end = g + 1 < starts.size() ? starts[g + 1].first : starts.front().first + 4;
            seg.corner = starts[g].second;
            seg.cells = std::max(3, static_cast<int>(std::ceil(cells_hint * (seg.end - seg.start) / 4 - 1e-9)));
            seg.first_node = node;
            for (int c = 0; c < seg.cells; ++c) t.node_diamond.push_back(seg.start + (seg.end - seg.start) * c / seg.cells);
            node += seg.cells;
            t.segments.push_back(seg);
        }
        index_segments(t);
        std::vector<double> missing;
        for (double d : t.node_diamond)
            if (!solved.count(d)) missing.push_back(d);
        std::vector<RayNodesAtCapacity> fresh(missing.size());
        in_parallel(missing.size(), solver_threads(), [&](std::size_t i) {
            solve_direction(unit(theta_of(missing[i])), fresh[i]);
        });
        for (std::size_t i = 0; i < missing.size(); ++i) solved[missing[i]] = std::move(fresh[i]);
        std::vector<const RayNodesAtCapacity*> nodes;
        for (double d : t.node_diamond) nodes.push_back(&solved.at(d));
        adopt(nodes);

        Check all;
        std::vector<std::pair<double, bool>> refined;
        for (std::size_t g = 0; g < t.segments.size(); ++g) {
            const auto& seg = t.segments[g];
            Check here;
            for (int c = 0; c < seg.cells; ++c)
                for (int qa = 0; qa <= per_cell; ++qa)  // qa = per_cell: the node's own direction
                    sample_ray(unit(theta_of(seg.start + (seg.end - seg.start) * (c + (qa < per_cell ? offset(qa) : 0.0)) / seg.cells)),
                               here);
            if (here.worst >= all.worst) all.at = here.at;
            all.worst = std::max(all.worst, here.worst);
            all.flux_ratio = std::max(all.flux_ratio, here.flux_ratio);
            all.count += here.count;
            refined.push_back(starts[g]);
            if (here.worst > refine_above * table_force_tolerance && round < max_rounds) {
                const double mid = 0.5 * (seg.start + seg.end);
                refined.emplace_back(mid >= 4 ? mid - 4 : mid, false);
            }
        }
        if (refined.size() == starts.size()) {
            finish(all);
            return t;
        }
        std::sort(refined.begin(), refined.end());
        starts = std::move(refined);
    }
}

}  // namespace ambc::solve
