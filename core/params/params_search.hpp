// Run-time parameters of core/search (kinodynamic hybrid A*, grid A*) and core/corridor:
// X(type, name, default, min, max, description), see param_list.hpp. Search names start with
// "search_", corridor names with "corridor_" (both modules share this file).
#pragma once

// Defaults follow the authors' code where the paper gives only symbols (design guide, sect. 4);
// the limits are Kestrel's: v_max must exceed the hard scenario's 3.9 m/s target so the vehicle
// can close a gap, and a_max = 5 m/s^2 keeps the per-axis input a_max/sqrt(3) = 2.9 m/s^2.
#define KESTREL_SEARCH_PARAMS(X)                                                                  \
    X(double, search_max_speed, 4.5, 0.1, 50.0, "v_max: bound on |v| of every primitive, m/s")    \
    X(double, search_max_accel, 5.0, 0.1, 50.0, "a_max: bound on |u| of every primitive, m/s^2")  \
    X(double, search_axis_accel, 0.0, 0.0, 50.0,                                                  \
      "a_mt: per-axis input bound (0: a_max/sqrt(3); inputs outside |u|<=a_max are skipped)")     \
    X(int, search_input_levels, 2, 1, 4, "n_a: input levels per side (2n_a+1 per axis)")          \
    X(int, search_duration_steps, 4, 1, 8, "n_t: primitive durations k*dT_m/n_t, k=1..n_t")       \
    X(double, search_max_duration_s, 0.3, 0.01, 2.0, "dT_m: longest primitive, s")                \
    X(double, search_time_weight, 1.0, 1.0e-3, 1.0e4, "rho in the cost (|u|^2 + rho) dT")         \
    X(double, search_horizon_weight, 1000.0, 0.0, 1.0e6, "K_t in h = lambda D + K_t (S_t - tau)") \
    X(double, search_horizon_s, 1.5, 0.1, 10.0, "S_t: search horizon; a node this deep ends it")  \
    X(double, search_goal_blend, 0.5, 0.0, 1.0, "phi: x_g = (1-phi) x_tc + phi x_tp(tau)")        \
    X(double, search_heuristic_weight, 10.0, 0.0, 1.0e4, "lambda_heu on the OBVP distance D")     \
    X(double, search_goal_motion, 0.0, 0.0, 1.0,                                                  \
      "share of the goal's velocity D lets it keep while the vehicle gets there (0: frozen)")     \
    X(double, search_goal_radius_m, 0.5, 0.01, 10.0, "a node this near x_g reaches the goal")     \
    X(double, search_voxel_m, 0.1, 0.01, 1.0, "state-merging voxel of the visited hash, m")       \
    X(double, search_velocity_bin_mps, 0.0, 0.0, 10.0,                                            \
      "velocity bin of the visited hash (0: position voxel only), m/s")                           \
    X(int, search_max_expansions, 120, 1, 1000000, "work budget: node expansions per search")     \
    X(double, search_check_step_m, 0.1, 0.005, 1.0,                                               \
      "collision-check spacing along primitives, m (never above the map resolution)")             \
    X(double, search_analytic_max_s, 3.0, 0.1, 30.0, "longest analytic (OBVP) expansion, s")      \
    X(double, search_escape_radius_m, 1.0, 0.0, 5.0,                                              \
      "an occupied start looks this far for the nearest free voxel, m")                           \
    X(int, search_grid_max_expansions, 20000, 1, 10000000, "grid A* expansion budget per call")   \
    KESTREL_CORRIDOR_PARAMS(X)

#define KESTREL_CORRIDOR_PARAMS(X)                                                         \
    X(double, corridor_max_growth_m, 0.5, 0.05, 5.0, "largest growth of one cube face, m") \
    X(double, corridor_growth_step_m, 0.1, 0.01, 1.0, "face growth step, m")               \
    X(double, corridor_overlap_m, 0.05, 0.005, 0.5,                                        \
      "half-size of the free cube around each meeting point that both cubes contain, m")
