/* ----------------------------------------------------------------------
   WETLB - repeated resolution of simultaneous contacts (seed paper Sec. 2.3)
------------------------------------------------------------------------- */

#include "contact_solver.h"

#include <Eigen/LU>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <queue>

namespace WETLB {
namespace Collision {

  bool needs_correction(double gap, double normal_approach_velocity, double dt,
                        double gap_threshold, double velocity_tolerance)
  {
    if (!(normal_approach_velocity > velocity_tolerance)) return false;
    return gap < gap_threshold || gap - normal_approach_velocity * dt < 0.0;
  }

  double rebound_impulse(double inv_mass1, double inv_mass2, const Vec3 &n, const Vec3 &a1,
                         const Vec3 &a2, double dt)
  {
    const double inv_sum = inv_mass1 + inv_mass2;
    if (!(inv_sum > 0.0)) return 0.0;
    return -dt * n.dot(a2 - a1) / inv_sum;
  }

  namespace {

    // Euclidean projection of p onto {v : a_k . v <= b_k} in 3D. Parallel constraints are merged (the
    // tightest kept); up to kEnumerate of them, the active sets of one, two and three constraints are
    // enumerated (the projection satisfies the KKT conditions of one of them); beyond, Hildreth's dual
    // coordinate ascent is run to convergence. Returns false if no feasible point was found.
    constexpr int kEnumerate = 10;
    constexpr int kHildrethSweeps = 10000;

    bool project_onto_polyhedron(const Vec3 &p, const std::vector<Vec3> &a_in,
                                 const std::vector<double> &b_in, Vec3 &out)
    {
      std::vector<Vec3> a;
      std::vector<double> b;
      for (size_t k = 0; k < a_in.size(); k++) {
        const Vec3 n = a_in[k].normalized();
        const double bound = b_in[k] / a_in[k].norm();
        bool merged = false;
        for (size_t j = 0; j < a.size() && !merged; j++)
          if (a[j].dot(n) > 1.0 - 1e-12) {
            b[j] = std::min(b[j], bound);
            merged = true;
          }
        if (!merged) {
          a.push_back(n);
          b.push_back(bound);
        }
      }
      const int m = static_cast<int>(a.size());
      constexpr double kFeasibility = 1e-12;
      const double scale = p.norm() + 1e-300;
      auto feasible = [&](const Vec3 &v) {
        for (int k = 0; k < m; k++)
          if (a[k].dot(v) > b[k] + kFeasibility * (std::fabs(b[k]) + scale)) return false;
        return true;
      };
      if (feasible(p)) {
        out = p;
        return true;
      }
      if (m > kEnumerate) {
        std::vector<double> lambda(m, 0.0);
        Vec3 v = p;
        for (int sweep = 0; sweep < kHildrethSweeps; sweep++) {
          double change = 0.0;
          for (int k = 0; k < m; k++) {
            const double next = std::max(0.0, lambda[k] + a[k].dot(v) - b[k]);
            v -= (next - lambda[k]) * a[k];
            change = std::max(change, std::fabs(next - lambda[k]));
            lambda[k] = next;
          }
          if (change <= 1e-15 * scale) break;
        }
        out = v;
        return feasible(v);
      }
      double best = INFINITY;
      bool found = false;
      auto consider = [&](std::initializer_list<int> set) {
        Eigen::Matrix3d g = Eigen::Matrix3d::Identity();
        Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
        int i = 0;
        for (int si : set) {
          int j = 0;
          for (int sj : set) g(i, j++) = a[si].dot(a[sj]);
          rhs[i++] = a[si].dot(p) - b[si];
        }
        Eigen::FullPivLU<Eigen::Matrix3d> lu(g);
        if (lu.rank() < 3)
          return;    // the identity padding makes a full set of n independent normals rank 3
        const Eigen::Vector3d lambda = lu.solve(rhs);
        Vec3 v = p;
        i = 0;
        for (int si : set) {
          if (lambda[i] < 0.0) return;
          v -= lambda[i++] * a[si];
        }
        const double dist = (v - p).squaredNorm();
        if (dist < best && feasible(v)) {
          best = dist;
          out = v;
          found = true;
        }
      };
      for (int i = 0; i < m; i++) {
        consider({i});
        for (int j = i + 1; j < m; j++) {
          consider({i, j});
          for (int k = j + 1; k < m; k++) consider({i, j, k});
        }
      }
      return found;
    }

    // The shock-propagation pass counts a contact as approaching above this fraction of the
    // solver's velocity tolerance (kRestingVelocityTolerance of the fastest surface speed): 100
    // times inside the tolerance the contacts are counted unresolved with, and far above the
    // round-off its own plastic impacts leave (about 1e-24 m/s in a resting bed), which must not
    // count as approaching. A resting sphere's drift velocity stays below it (test
    // lammps.resting_output).
    constexpr double kShockTolerance = 1e-2;

    // contacts whose normal is closer to horizontal than this (|n . up| below it) join the bodies they
    // touch into one level of the shock-propagation pass: side-by-side neighbours are resolved together
    constexpr double kLateralContact = 0.5;

    int find_root(std::vector<int> &parent, int b)
    {
      while (parent[b] != b) b = parent[b] = parent[parent[b]];
      return b;
    }

    // union-find over the bodies: those joined by a sphere-sphere contact for which joins(c)
    // holds share a root (the smallest index of the group); find_root gives it
    template <class Joins>
    std::vector<int> join_bodies(int nbodies, const std::vector<SolverContact> &contacts,
                                 Joins joins)
    {
      std::vector<int> parent(nbodies);
      for (int b = 0; b < nbodies; b++) parent[b] = b;
      for (const SolverContact &c : contacts)
        if (c.body2 >= 0 && joins(c)) {
          const int r1 = find_root(parent, c.body1), r2 = find_root(parent, c.body2);
          if (r1 != r2) parent[std::max(r1, r2)] = std::min(r1, r2);
        }
      return parent;
    }

    // The levels of shock propagation: the groups of bodies joined in parent (union-find), numbered
    // in the order of their first body, with the lowest height of each
    struct Levels {
      std::vector<int> of;    // per body
      std::vector<int> root;
      std::vector<double> height;
    };

    Levels make_levels(std::vector<int> &parent, const std::vector<double> &heights)
    {
      const int nbodies = static_cast<int>(parent.size());
      Levels levels;
      levels.of.assign(nbodies, -1);
      for (int b = 0; b < nbodies; b++) {
        const int r = find_root(parent, b);
        if (levels.of[r] < 0) {
          levels.of[r] = static_cast<int>(levels.root.size());
          levels.root.push_back(r);
          levels.height.push_back(heights[b]);
        }
        levels.of[b] = levels.of[r];
        levels.height[levels.of[b]] = std::min(levels.height[levels.of[b]], heights[b]);
      }
      return levels;
    }

    // The support graph of the levels (Guendelman, Bridson & Fedkiw 2003, Sec. 6, the contact
    // graph): an edge from level a to level b for each contact that is not lateral between a body
    // of a below it and a body of b above it (b rests on a)
    std::vector<std::vector<int>> support_edges(const Levels &levels,
                                                const std::vector<SolverContact> &contacts,
                                                const Vec3 &up)
    {
      std::vector<std::vector<int>> out(levels.root.size());
      for (const SolverContact &c : contacts) {
        if (c.body2 < 0) continue;
        const double rise = c.contact.normal.dot(up);    // n from body 1 to body 2
        if (std::fabs(rise) < kLateralContact) continue;
        const int lower = levels.of[rise > 0.0 ? c.body1 : c.body2];
        const int upper = levels.of[rise > 0.0 ? c.body2 : c.body1];
        if (lower != upper) out[lower].push_back(upper);
      }
      return out;
    }

    // Strongly connected components of a directed graph (Tarjan 1972, without recursion): the
    // component of each node
    std::vector<int> strong_components(const std::vector<std::vector<int>> &out)
    {
      const int n = static_cast<int>(out.size());
      std::vector<int> index(n, -1), low(n, 0), component(n, -1), stack;
      std::vector<char> on_stack(n, 0);
      std::vector<std::pair<int, std::size_t>> calls;
      int next = 0, ncomponents = 0;
      auto visit = [&](int v) {
        index[v] = low[v] = next++;
        stack.push_back(v);
        on_stack[v] = 1;
        calls.emplace_back(v, 0);
      };
      for (int s = 0; s < n; s++) {
        if (index[s] >= 0) continue;
        visit(s);
        while (!calls.empty()) {
          const int v = calls.back().first;
          if (calls.back().second < out[v].size()) {
            const int w = out[v][calls.back().second++];
            if (index[w] < 0)
              visit(w);
            else if (on_stack[w])
              low[v] = std::min(low[v], index[w]);
            continue;
          }
          if (low[v] == index[v]) {
            int w;
            do {
              w = stack.back();
              stack.pop_back();
              on_stack[w] = 0;
              component[w] = ncomponents;
            } while (w != v);
            ncomponents++;
          }
          calls.pop_back();
          if (!calls.empty()) low[calls.back().first] = std::min(low[calls.back().first], low[v]);
        }
      }
      return component;
    }

    // A topological order of the levels of an acyclic support graph (Kahn 1962): a level after
    // every level it rests on; of the levels free to go next, the lowest first (then the first
    // numbered)
    std::vector<int> support_order(const Levels &levels, const std::vector<std::vector<int>> &out)
    {
      const int n = static_cast<int>(out.size());
      std::vector<int> pending(n, 0), order;
      for (const auto &edges : out)
        for (int b : edges) pending[b]++;
      auto later = [&](int a, int b) {
        if (levels.height[a] != levels.height[b]) return levels.height[a] > levels.height[b];
        return a > b;
      };
      std::priority_queue<int, std::vector<int>, decltype(later)> ready(later);
      for (int l = 0; l < n; l++)
        if (pending[l] == 0) ready.push(l);
      while (!ready.empty()) {
        const int l = ready.top();
        ready.pop();
        order.push_back(l);
        for (int b : out[l])
          if (--pending[b] == 0) ready.push(b);
      }
      return order;
    }

    // The exact frictionless plastic projection of a level (shock_propagation, step 2): the
    // velocities of its bodies closest to the given ones in the metric of the masses (the least
    // kinetic energy of the change) at which no constraint a . (v_i - v_j) <= b is violated (j < 0:
    // a wall or a body of a lower level, held fixed: its velocity is in b). Primal active-set
    // method (Nocedal & Wright 2006, Sec. 16.5) in y_b = sqrt(m_b) v_b, started from a feasible
    // point (the level moved as one body): each step solves the equality problem of the working
    // set and moves towards it until a constraint blocks (which joins the set: it is independent
    // of the set, since the step keeps the set's rows), and a constraint of the set whose
    // multiplier is negative leaves it. Ends at the projection (every multiplier >= 0); returns
    // false when it does not within kLevelSteps steps or the equations become singular (the
    // caller keeps the feasible start).
    struct LevelRow {
      int i, j;      // indices into the level's bodies (j < 0: none)
      Vec3 a;
      double b;
    };
    constexpr int kLevelSteps = 400;
    constexpr std::size_t kLevelBodies = 64;    // larger levels are moved as one body

    bool project_level(const std::vector<double> &mass, const std::vector<Vec3> &target,
                       const std::vector<LevelRow> &rows, std::vector<Vec3> &v)
    {
      const int n = static_cast<int>(mass.size()), m = static_cast<int>(rows.size());
      std::vector<double> root(n);
      for (int b = 0; b < n; b++) root[b] = std::sqrt(mass[b]);
      // in y: x the point, p the target; a row's coefficients on its bodies a / sqrt(m)
      std::vector<Vec3> x(n), p(n);
      double scale = 0.0;
      for (int b = 0; b < n; b++) {
        x[b] = root[b] * v[b];
        p[b] = root[b] * target[b];
        scale = std::max(scale, std::max(x[b].norm(), p[b].norm()));
      }
      auto coefficient = [&](const LevelRow &r, int side) {
        return side == 0 ? Vec3(r.a / root[r.i]) : Vec3(-r.a / root[r.j]);
      };
      auto row_dot = [&](const LevelRow &r, const std::vector<Vec3> &y) {
        double d = coefficient(r, 0).dot(y[r.i]);
        if (r.j >= 0) d += coefficient(r, 1).dot(y[r.j]);
        return d;
      };
      const double eps = 1e-13 * (scale + 1e-300);
      std::vector<int> set;
      std::vector<char> in_set(m, 0);
      std::vector<Vec3> goal(n), d(n);
      for (int step = 0; step < kLevelSteps; step++) {
        // the equality problem: goal = p - A_W^T lambda, A_W goal = b_W
        const int w = static_cast<int>(set.size());
        Eigen::VectorXd lambda(w);
        if (w > 0) {
          Eigen::MatrixXd g = Eigen::MatrixXd::Zero(w, w);
          Eigen::VectorXd rhs(w);
          for (int k = 0; k < w; k++) {
            const LevelRow &rk = rows[set[k]];
            rhs[k] = row_dot(rk, p) - rk.b;
            for (int l = 0; l <= k; l++) {
              const LevelRow &rl = rows[set[l]];
              double value = 0.0;
              const int bk[2] = {rk.i, rk.j}, bl[2] = {rl.i, rl.j};
              for (int sk = 0; sk < 2; sk++)
                for (int sl = 0; sl < 2; sl++)
                  if (bk[sk] >= 0 && bk[sk] == bl[sl])
                    value += coefficient(rk, sk).dot(coefficient(rl, sl));
              g(k, l) = g(l, k) = value;
            }
          }
          Eigen::LDLT<Eigen::MatrixXd> ldlt(g);
          if (ldlt.info() != Eigen::Success) return false;
          lambda = ldlt.solve(rhs);
          if (!lambda.allFinite() || !(ldlt.rcond() > 1e-12)) return false;
        }
        goal = p;
        for (int k = 0; k < w; k++) {
          const LevelRow &r = rows[set[k]];
          goal[r.i] -= lambda[k] * coefficient(r, 0);
          if (r.j >= 0) goal[r.j] -= lambda[k] * coefficient(r, 1);
        }
        double size = 0.0;
        for (int b = 0; b < n; b++) {
          d[b] = goal[b] - x[b];
          size = std::max(size, d[b].norm());
        }
        if (size <= eps) {
          int worst = -1;
          for (int k = 0; k < w; k++)
            if (lambda[k] < 0.0 && (worst < 0 || lambda[k] < lambda[worst])) worst = k;
          if (worst < 0) {
            for (int b = 0; b < n; b++) v[b] = x[b] / root[b];
            return true;
          }
          in_set[set[worst]] = 0;
          set.erase(set.begin() + worst);
          continue;
        }
        double alpha = 1.0;
        int blocking = -1;
        for (int k = 0; k < m; k++) {
          if (in_set[k]) continue;
          const double ad = row_dot(rows[k], d);
          if (!(ad > 1e-14 * size)) continue;
          const double t = std::max(0.0, (rows[k].b - row_dot(rows[k], x)) / ad);
          if (t < alpha) alpha = t, blocking = k;
        }
        for (int b = 0; b < n; b++) x[b] += alpha * d[b];
        if (blocking >= 0) {
          set.push_back(blocking);
          in_set[blocking] = 1;
        }
      }
      return false;
    }

    // supported (optional): per body, whether the pass may treat it (levels of other bodies are
    // left as they are)
    void shock_propagation(std::vector<Body> &bodies, const std::vector<SolverContact> &contacts,
                           const SolverOptions &options, double tolerance, SolveResult &result,
                           const std::vector<char> *supported = nullptr)
    {
      const double dt = options.dt;
      const Vec3 &up = options.up;
      const std::vector<double> &heights = *options.heights;
      result.shock_propagation = true;
      const int nbodies = static_cast<int>(bodies.size());
      const int ncontacts = static_cast<int>(contacts.size());

      // levels: bodies joined by near-horizontal contacts, in the order of support
      std::vector<int> parent = join_bodies(nbodies, contacts, [&](const SolverContact &c) {
        return std::fabs(c.contact.normal.dot(up)) < kLateralContact;
      });
      Levels levels = make_levels(parent, heights);
      // Levels that hold each other up through a cycle of contacts are one level: the strongly
      // connected components of the support graph
      {
        const std::vector<int> component =
            strong_components(support_edges(levels, contacts, up));
        std::vector<int> first(levels.root.size(), -1);
        for (std::size_t l = 0; l < levels.root.size(); l++) {
          int &f = first[component[l]];
          if (f < 0) {
            f = static_cast<int>(l);
            continue;
          }
          const int r1 = find_root(parent, levels.root[f]), r2 = find_root(parent, levels.root[l]);
          if (r1 != r2) parent[std::max(r1, r2)] = std::min(r1, r2);
        }
        levels = make_levels(parent, heights);
      }
      const std::vector<int> &level_of = levels.of, &level_root = levels.root;
      const int nlevels = static_cast<int>(level_root.size());
      const std::vector<int> order = support_order(levels, support_edges(levels, contacts, up));
      std::vector<int> rank(nlevels);
      for (int r = 0; r < nlevels; r++) rank[order[r]] = r;

      // each contact belongs to the later of the levels of its bodies (walls come first)
      std::vector<std::vector<int>> level_contacts(nlevels), level_bodies(nlevels);
      for (int b = 0; b < nbodies; b++) level_bodies[level_of[b]].push_back(b);
      for (int k = 0; k < ncontacts; k++) {
        const SolverContact &c = contacts[k];
        int l = level_of[c.body1];
        if (c.body2 >= 0 && rank[level_of[c.body2]] > rank[l]) l = level_of[c.body2];
        level_contacts[l].push_back(k);
      }

      for (int r = 0; r < nlevels; r++) {
        const int level = order[r];
        if (supported && !(*supported)[level_root[level]]) continue;
        auto movable = [&](int b) {
          return b >= 0 && level_of[b] == level;
        };
        auto approaching = [&](const SolverContact &c, double &c0) {
          Body b1 = bodies[c.body1];
          Body b2 = c.body2 >= 0 ? bodies[c.body2] : c.wall;
          c0 = contact_velocity(b1, b2, c.contact.normal).dot(c.contact.normal);
          return needs_correction(c.gap, c0, dt, c.model.gap_threshold, tolerance);
        };
        // 1. plastic impacts within the level, the levels below held fixed (infinite mass)
        bool any = true;
        for (int sweep = 0; sweep < options.shock_sweeps && any; sweep++) {
          any = false;
          for (int k : level_contacts[level]) {
            const SolverContact &c = contacts[k];
            double c0;
            if (!approaching(c, c0)) continue;
            Body b1 = bodies[c.body1];
            Body b2 = c.body2 >= 0 ? bodies[c.body2] : c.wall;
            if (!movable(c.body1)) b1.inv_mass = 0.0;
            if (!movable(c.body2)) b2.inv_mass = 0.0;
            Contact plastic = c.contact;
            plastic.e_dry = 0.0;
            plastic.friction = 0.0;    // what resting_contacts left approaching: normal impulses
            const double energy_before = b1.kinetic_energy() + b2.kinetic_energy();
            ResolvedImpact ri;
            ri.contact = k;
            ri.shock = true;
            ri.impact = stereomechanical_impact(b1, b2, plastic, RestitutionLaw::dry(), c.model.mu);
            apply_impulse(b1, b2, c.contact.normal, ri.impact.impulse);
            ri.energy_loss = energy_before - (b1.kinetic_energy() + b2.kinetic_energy());
            if (movable(c.body1)) bodies[c.body1] = b1;
            if (movable(c.body2)) bodies[c.body2] = b2;
            result.energy_dissipated += ri.energy_loss;
            result.impacts.push_back(ri);
            any = true;
          }
        }
        if (!any) continue;

        // 2. still approaching: the exact frictionless plastic projection of the level
        // (project_level), the levels below held fixed. Its feasible start: the level moved as one
        // body (its momentum-weighted mean velocity, so that no contact inside it approaches),
        // projected onto the velocities at which no contact with the walls or the levels below
        // approaches (the normal approach velocity depends on the translational velocities alone,
        // since ((R1 w1 + R2 w2) x n) . n = 0). From there each body gets its own velocity, the
        // nearest to the one it came with, and keeps its spin: moved rigidly, the spheres beside
        // one that rests on the level below would hang on it, and the friction spins of the
        // resting solve would be pumped every step (test
        // ContactSolver.ARowTheShockPassTakesComesToRestWithoutSpinOrHanging). A level of more
        // than kLevelBodies bodies, or one whose projection fails, moves as one body, its spins
        // set to 0 (rotational energy is only taken out).
        double mass = 0.0;
        Vec3 momentum = Vec3::Zero();
        double energy_before = 0.0;
        for (int b : level_bodies[level]) {
          mass += 1.0 / bodies[b].inv_mass;
          momentum += bodies[b].v / bodies[b].inv_mass;
          energy_before += bodies[b].kinetic_energy();
        }
        const Vec3 mean = momentum / mass;
        // the level's bodies numbered for project_level
        const std::vector<int> &members = level_bodies[level];
        std::vector<int> local(nbodies, -1);
        std::vector<double> masses;
        std::vector<Vec3> given;
        for (int b : members) {
          local[b] = static_cast<int>(masses.size());
          masses.push_back(1.0 / bodies[b].inv_mass);
          given.push_back(bodies[b].v);
        }
        // the contacts' constraints: with the walls and the levels below for the common velocity
        // (normals, bounds), and all of them for each body's own (level_rows)
        std::vector<Vec3> normals;
        std::vector<double> bounds;
        std::vector<LevelRow> level_rows;
        for (int k : level_contacts[level]) {
          const SolverContact &c = contacts[k];
          const double bound = c.gap >= c.model.gap_threshold ? std::max(0.0, c.gap / dt) : 0.0;
          if (movable(c.body1) && movable(c.body2)) {
            // inside the level, n . (v1 - v2) <= bound: the common velocity meets it (0 here);
            // half a tolerance inside where that allows (at gap / dt exactly round-off would
            // leave an approach)
            level_rows.push_back({local[c.body1], local[c.body2], c.contact.normal,
                                  std::max(0.0, bound - 0.5 * tolerance)});
            continue;
          }
          const int moving = movable(c.body1) ? c.body1 : c.body2;
          // C0 = n . (v1 - v2) <= bound, as a . v_level <= b
          const double sign = moving == c.body1 ? 1.0 : -1.0;
          const Vec3 a = sign * c.contact.normal;
          const Vec3 other = c.body2 < 0 ? c.wall.v
                                         : bodies[moving == c.body1 ? c.body2 : c.body1].v;
          normals.push_back(a);
          // half a tolerance inside, so that round-off cannot leave the contact approaching
          bounds.push_back(bound + a.dot(other) - 0.5 * tolerance);
          level_rows.push_back({local[moving], -1, a, bounds.back()});
        }
        Vec3 projected = Vec3::Zero();
        if (!project_onto_polyhedron(mean, normals, bounds, projected)) {
          // a level held on opposite sides (e.g. a row that fits between two walls) has no room
          // for the margins: without them its velocity along those normals is the bodies' it
          // touches
          for (double &b : bounds) b += 0.5 * tolerance;
          if (!project_onto_polyhedron(mean, normals, bounds, projected)) continue;
        }
        // then each body of the level its own velocity: the exact frictionless projection from
        // the common one, which lets the bodies beside a resting one fall onto their own supports
        // and keeps the motion the resting solve's friction left wherever no contact needs a change
        // (a bound the common velocity met only without its margin is taken as it met it)
        for (LevelRow &r : level_rows)
          if (r.j < 0) r.b = std::max(r.b, r.a.dot(projected));
        std::vector<Vec3> relaxed(members.size(), projected);
        const bool exact = members.size() <= kLevelBodies &&
            project_level(masses, given, level_rows, relaxed);
        double energy_after = 0.0;
        for (int b : members) {
          if (exact) {
            bodies[b].v = relaxed[local[b]];
          } else {
            bodies[b].v = projected;
            bodies[b].omega = Vec3::Zero();
          }
          energy_after += bodies[b].kinetic_energy();
        }
        result.energy_dissipated += energy_before - energy_after;
        result.projections++;
      }
    }

    // visit(k) for the contacts in the pass order; distributed, with the exchange after each colour
    template <class Visit>
    void in_colour_order(std::vector<Body> &bodies, const std::vector<int> &order,
                         const SolverOptions &options, Visit &&visit)
    {
      if (!options.exchange) {
        for (int k : order) visit(k);
        return;
      }
      int begin = 0;
      for (int end : *options.colour_ends) {
        for (int p = begin; p < end; p++) visit(order[p]);
        options.exchange->colour_done(bodies, order, begin, end);
        begin = end;
      }
    }

    // Resting contacts: the simultaneous perfectly plastic impact with Coulomb friction of all
    // contacts at once, by projected Gauss-Seidel on accumulated impulses (Moreau 1988; Jean 1999,
    // Comput. Methods Appl. Mech. Eng. 177; Erleben 2007). Contact k has the normal impulse
    // P_n >= 0 that leaves its normal approach C0 at the Sec. 2.3 bound (0 below the detection gap
    // or closed_gap, gap / dt above them: no overlap at the next step) and a tangential impulse
    // |P_t| <= f P_n that stops its slip. Unlike impacts applied in turn, an accumulated impulse
    // can be taken back when the other contacts of a body have done its work: a sphere falling
    // into a hollow by g dt ends at rest (the projection of its velocity onto the set where no
    // contact approaches, in the metric of the masses), where applying each contact's impact in turn leaves it separating from
    // some of them and, through the friction of the first contacts that saw the whole fall, spinning
    // at g dt / R every step (a spin no contact takes back; in a fluid the spinning surfaces drive
    // a steady flow). For one contact this is the stereomechanical impact with e = 0, P_n = m* C0,
    // P_t = min((2/7) m* S0, f P_n) (Eqs. 27-31, 44-46), since for spheres a tangential impulse
    // changes no normal velocity at the contact. Returns whether the sweeps converged.
    // The passes start from the impulses of the last step (SolverContact::warm_impulse: a bed at
    // rest needs nearly the same every step) and end when no velocity changes by more than
    // kRestingConvergence times the fastest resting approach (or the velocity tolerance), or after
    // kRestingSweeps; what is left approaching then goes to shock propagation. From rest the change
    // falls by about 0.9 per pass in a settled 64-sphere bed (unittest/lammps/inputs/in.bed64):
    // 1e-5 after some 95 passes. (Over-relaxing the normal impulses converged faster at first but
    // stalled with friction.)
    constexpr double kRestingConvergence = 1e-5;
    constexpr int kRestingSweeps = 200;

    bool resting_contacts(std::vector<Body> &bodies, const std::vector<SolverContact> &contacts,
                          const std::vector<int> &order, const SolverOptions &options,
                          double tolerance, SolveResult &result)
    {
      const double dt = options.dt, closed_gap = options.closed_gap;
      Exchange *exchange = options.exchange;
      const int ncontacts = static_cast<int>(contacts.size());
      std::vector<double> normal(ncontacts, 0.0), approach(ncontacts, 0.0);
      std::vector<Vec3> tangential(ncontacts, Vec3::Zero());
      std::vector<Impact> template_impact(ncontacts);
      Body wall;
      double energy_before = 0.0;
      for (const Body &b : bodies) energy_before += b.kinetic_energy();
      for (int k = 0; k < ncontacts; k++) {
        const SolverContact &c = contacts[k];
        const Body &b2 = c.body2 >= 0 ? bodies[c.body2] : c.wall;
        approach[k] = contact_velocity(bodies[c.body1], b2, c.contact.normal).dot(c.contact.normal);
        if (needs_correction(c.gap, approach[k], dt, c.model.gap_threshold, tolerance)) {
          Contact plastic = c.contact;
          plastic.e_dry = 0.0;
          plastic.friction = 0.0;
          template_impact[k] =
              stereomechanical_impact(bodies[c.body1], b2, plastic, RestitutionLaw::dry(), c.model.mu);
        }
      }
      // the scale of the convergence test: the fastest resting approach before any impulse
      double scale = 0.0;
      for (int k = 0; k < ncontacts; k++) scale = std::max(scale, approach[k]);
      if (exchange) scale = exchange->max(scale);
      // warm start: the last step's impulses, within the Coulomb cone
      in_colour_order(bodies, order, options, [&](int k) {
        const SolverContact &c = contacts[k];
        if (c.warm_impulse.isZero(0.0)) return;
        Body &b1 = bodies[c.body1];
        Body &b2 = c.body2 >= 0 ? bodies[c.body2] : (wall = c.wall);
        if (!(b1.inv_mass + b2.inv_mass > 0.0)) return;
        const Vec3 &n = c.contact.normal;
        normal[k] = std::max(0.0, c.warm_impulse.dot(n));
        Vec3 t = c.warm_impulse - c.warm_impulse.dot(n) * n;
        const double limit = c.contact.friction * normal[k], size = t.norm();
        if (size > limit) t *= size > 0.0 ? limit / size : 0.0;
        tangential[k] = t;
        apply_impulse(b1, b2, n, normal[k] * n + t);
      });
      bool converged = false;
      for (int sweep = 0; sweep < kRestingSweeps && !converged; sweep++) {
        double change = 0.0;
        in_colour_order(bodies, order, options, [&](int k) {
          const SolverContact &c = contacts[k];
          Body &b1 = bodies[c.body1];
          Body &b2 = c.body2 >= 0 ? bodies[c.body2] : (wall = c.wall);
          const double inv_sum = b1.inv_mass + b2.inv_mass;
          if (!(inv_sum > 0.0)) return;
          const Vec3 &n = c.contact.normal;
          const double bound =
              c.gap >= c.model.gap_threshold && c.gap > closed_gap ? c.gap / dt : 0.0;
          Vec3 g = contact_velocity(b1, b2, n);
          // normal: C0 changes by -(1/m1 + 1/m2) dP_n
          const double next =
              std::max(0.0, normal[k] + (g.dot(n) - bound) / inv_sum);
          const double dn = next - normal[k];
          if (dn != 0.0) {
            apply_impulse(b1, b2, n, dn * n);
            normal[k] = next;
            change = std::max(change, inv_sum * std::fabs(dn));
          }
          // tangential: the slip changes by -(7/2) (1/m1 + 1/m2) dP_t
          const double limit = c.contact.friction * normal[k];
          if (!(limit > 0.0) && tangential[k].isZero(0.0)) return;
          g = contact_velocity(b1, b2, n);
          Vec3 t = tangential[k] + (2.0 / 7.0) / inv_sum * (g - g.dot(n) * n);
          const double size = t.norm();
          if (size > limit) t *= size > 0.0 ? limit / size : 0.0;
          const Vec3 dt_impulse = t - tangential[k];
          if (!dt_impulse.isZero(0.0)) {
            apply_impulse(b1, b2, n, dt_impulse);
            tangential[k] = t;
            change = std::max(change, 3.5 * inv_sum * dt_impulse.norm());
          }
        });
        if (exchange) change = exchange->max(change);
        result.resting_sweeps = sweep + 1;
        converged = !(change > std::max(tolerance, kRestingConvergence * scale));
      }
      result.resting_impulse.assign(ncontacts, Vec3::Zero());
      for (int k = 0; k < ncontacts; k++) {
        if (normal[k] == 0.0 && tangential[k].isZero(0.0)) continue;
        const Vec3 &n = contacts[k].contact.normal;
        result.resting_impulse[k] = normal[k] * n + tangential[k];
        ResolvedImpact r;
        r.contact = k;
        r.impact = template_impact[k];
        r.impact.normal_approach_velocity = approach[k];
        r.impact.impulse = normal[k] * n + tangential[k];
        r.impact.normal_impulse = normal[k];
        r.impact.tangential_impulse = tangential[k].norm();
        r.impact.restitution = 0.0;
        r.impact.applied_restitution = 0.0;
        r.impact.regime = r.impact.tangential_impulse <
                contacts[k].contact.friction * normal[k] * (1.0 - 1e-12)
            ? Regime::Sticking
            : Regime::Sliding;
        r.shock = true;
        result.impacts.push_back(r);
      }
      double energy_after = 0.0;
      for (const Body &b : bodies) energy_after += b.kinetic_energy();
      result.energy_dissipated += energy_before - energy_after;
      return converged;
    }

    double velocity_scale(const std::vector<Body> &bodies,
                          const std::vector<SolverContact> &contacts)
    {
      double scale = 0.0;
      for (const Body &b : bodies) scale = std::max(scale, b.v.norm() + b.radius * b.omega.norm());
      for (const SolverContact &c : contacts)
        if (c.body2 < 0) scale = std::max(scale, c.wall.v.norm());
      return scale;
    }
  }    // namespace

  SolveResult resolve_contacts(std::vector<Body> &bodies,
                               const std::vector<SolverContact> &contacts,
                               const SolverOptions &options)
  {
    SolveResult result;
    const double dt = options.dt;
    const double tolerance = options.velocity_tolerance >= 0.0
        ? options.velocity_tolerance
        : kRestingVelocityTolerance * velocity_scale(bodies, contacts);
    const bool shock = options.heights != nullptr;
    Body wall;

    auto approach = [&](const SolverContact &c, const Body &b1, const Body &b2) {
      return contact_velocity(b1, b2, c.contact.normal).dot(c.contact.normal);
    };
    auto active = [&](const SolverContact &c, const Body &b1, const Body &b2) {
      return needs_correction(c.gap, approach(c, b1, b2), dt, c.model.gap_threshold, tolerance);
    };

    // the pass order: the given permutation, or the list order
    std::vector<int> list_order;
    if (!options.order) {
      list_order.resize(contacts.size());
      for (std::size_t k = 0; k < contacts.size(); ++k) list_order[k] = static_cast<int>(k);
    }
    const std::vector<int> &order = options.order ? *options.order : list_order;
    assert(order.size() == contacts.size());

    // the approach velocity of Sec. 2.3's film is that of the first impact of a contact
    std::vector<double> approach_velocity(contacts.size());
    for (std::size_t k = 0; k < contacts.size(); ++k)
      approach_velocity[k] = contacts[k].approach_velocity;

    // Gauss-Seidel passes; with shock propagation, only while some contact approaches fast
    Exchange *exchange = options.exchange;
    assert(!exchange || (options.colour_ends && !options.colour_ends->empty() &&
                         options.colour_ends->back() == static_cast<int>(order.size())));
    bool fast = true;
    while (fast && result.sweeps < options.max_sweeps) {
      fast = false;
      ++result.sweeps;
      in_colour_order(bodies, order, options, [&](int k) {
        const SolverContact &c = contacts[k];
        Body &b1 = bodies[c.body1];
        Body &b2 = c.body2 >= 0 ? bodies[c.body2] : (wall = c.wall);
        if (!active(c, b1, b2)) return;
        // with shock propagation, the slow approaches are resting contacts (resting_contacts),
        // unless the pair came in fast before the film slowed it (an impact of the law, whose St
        // is that of the approach before the film)
        if (shock && approach(c, b1, b2) <= options.resting_velocity &&
            !(approach_velocity[k] > options.resting_velocity))
          return;
        const double energy_before = b1.kinetic_energy() + b2.kinetic_energy();
        ResolvedImpact r;
        r.contact = k;
        r.impact = stereomechanical_impact(b1, b2, c.contact, c.model.law, c.model.mu,
                                           approach_velocity[k]);
        approach_velocity[k] = 0.0;
        apply_impulse(b1, b2, c.contact.normal, r.impact.impulse);
        r.energy_loss = energy_before - (b1.kinetic_energy() + b2.kinetic_energy());
        result.energy_dissipated += r.energy_loss;
        result.impacts.push_back(r);
        fast = true;
      });
      if (exchange) fast = exchange->max(fast ? 1.0 : 0.0) > 0.0;
    }

    auto count_active = [&]() {
      long n = 0;
      for (const SolverContact &c : contacts) {
        const Body &b2 = c.body2 >= 0 ? bodies[c.body2] : c.wall;
        if (active(c, bodies[c.body1], b2)) ++n;
      }
      return static_cast<int>(exchange ? exchange->sum(n) : n);
    };
    if (fast && !shock) {
      result.unresolved = count_active();
      return result;
    }
    if (shock && count_active() > 0) {
      const double shock_tolerance = kShockTolerance * tolerance;
      resting_contacts(bodies, contacts, order, options, tolerance, result);
      if (exchange) {
        // what the serial solve gives shock propagation is among these (it takes the contacts
        // of supported bodies only): the caller solves the step gathered if any is left
        double left = 0.0;
        for (const SolverContact &c : contacts) {
          const Body &b2 = c.body2 >= 0 ? bodies[c.body2] : c.wall;
          if (needs_correction(c.gap, approach(c, bodies[c.body1], b2), dt,
                               c.model.gap_threshold, kShockTolerance * tolerance))
            left = 1.0;
        }
        result.shock_needed = exchange->max(left) > 0.0;
        result.unresolved = count_active();
        return result;
      }
      // what the passes left approaching faster than kShockTolerance of the tolerance (they end
      // at 1e-5 of the approach) goes to shock propagation, whose plastic impacts leave a column
      // or a sphere on a wall at rest. Only for bodies that rest on a wall through the network
      // of contacts (a wall contact within the detection gap or with a resting impulse): the pass
      // holds the levels below as immovable, which for spheres pressed together in free fall
      // (drafting, kissing) would not conserve their momentum. Elsewhere what is left is counted
      // as unresolved.
      const int nbodies = static_cast<int>(bodies.size());
      std::vector<int> parent =
          join_bodies(nbodies, contacts, [](const SolverContact &) { return true; });
      std::vector<char> supported(nbodies, 0);
      for (std::size_t k = 0; k < contacts.size(); k++)
        if (contacts[k].body2 < 0 &&
            (contacts[k].gap < contacts[k].model.gap_threshold ||
             (k < result.resting_impulse.size() && !result.resting_impulse[k].isZero(0.0))))
          supported[find_root(parent, contacts[k].body1)] = 1;
      for (int b = 0; b < nbodies; b++) supported[b] = supported[find_root(parent, b)];
      bool left = false;
      for (const SolverContact &c : contacts) {
        if (!supported[c.body1]) continue;
        const Body &b2 = c.body2 >= 0 ? bodies[c.body2] : c.wall;
        left = left || needs_correction(c.gap, approach(c, bodies[c.body1], b2), dt,
                                        c.model.gap_threshold, shock_tolerance);
      }
      if (left) shock_propagation(bodies, contacts, options, shock_tolerance, result, &supported);
      result.unresolved = count_active();
    }
    return result;
  }

  SolveResult resolve_contacts(std::vector<Body> &bodies,
                               const std::vector<SolverContact> &contacts, double dt,
                               int max_sweeps)
  {
    SolverOptions options;
    options.dt = dt;
    options.max_sweeps = max_sweeps;
    return resolve_contacts(bodies, contacts, options);
  }

}    // namespace Collision
}    // namespace WETLB
