// Run-time parameters of core/backend: X(type, name, default, min, max, description), see
// param_list.hpp. Names start with "backend_".
#pragma once

#define KESTREL_BACKEND_PARAMS(X)                                                                  \
    X(double, backend_max_speed, 4.5, 0.1, 50.0, "v_max: speed bound |v|, m/s")                    \
    X(double, backend_max_accel, 5.0, 0.1, 100.0, "a_max: acceleration bound |a|, m/s^2")          \
    X(double, backend_time_weight, 1000.0, 0.0, 1.0e6, "rho_t on the total duration")              \
    X(double, backend_barrier_weight, 1.0, 1.0e-9, 1.0e3, "kappa of the waypoint log barrier J_F") \
    X(double, backend_speed_penalty_weight, 100.0, 0.0, 1.0e9, "rho_v of the J_D speed term")      \
    X(double, backend_accel_penalty_weight, 100.0, 0.0, 1.0e9, "rho_a of the J_D accel term")      \
    X(double, backend_penalty_limit_scale, 0.9, 0.1, 1.0,                                          \
      "J_D penalizes above this share of v_max and a_max (the margin the optimizer aims at)")      \
    X(double, backend_corridor_penalty_weight, 1.0e5, 0.0, 1.0e12,                                 \
      "rho_c of the sampled penalty on leaving a piece's cube")                                    \
    X(double, backend_corridor_margin_m, 0.02, 0.0, 0.5,                                           \
      "the corridor penalty acts on each cube shrunk by this (at most a quarter side)")            \
    X(int, backend_samples_per_piece, 8, 1, 64,                                                    \
      "K: penalty samples per piece (K + 1 points, trapezoid weights)")                            \
    X(bool, backend_path_guess, true, false, true,                                                 \
      "a tracking plan also starts from the front end's own path and timing (a third guess)")      \
    X(double, backend_initial_speed_fraction, 0.5, 0.05, 1.0,                                      \
      "initial durations: waypoint distance / (this * v_max)")                                     \
    X(int, backend_max_iterations, 40, 1, 100000, "L-BFGS iteration budget per round")             \
    X(int, backend_max_evaluations, 200, 1, 1000000, "L-BFGS cost-evaluation budget per round")    \
    X(int, backend_max_call_evaluations, 1600, 64, 1000000,                                        \
      "cost-evaluation budget of one back-end call, all rounds and attempts together")             \
    X(int, backend_line_search_trials, 12, 1, 100, "trial budget of one line search")              \
    X(double, backend_max_step, 1.0, 1.0e-3, 100.0,                                                \
      "largest change of any variable in one line-search trial (m, or time variable)")             \
    X(double, backend_gradient_tolerance, 1.0e-5, 0.0, 1.0, "L-BFGS relative gradient stop")       \
    X(double, backend_decrease_tolerance, 1.0e-6, 0.0, 1.0,                                        \
      "L-BFGS relative decrease stop over 3 iterations (0: off)")                                  \
    X(int, backend_split_rounds, 3, 0, 16, "split-and-reoptimize rounds after the first run")      \
    X(int, backend_recovery_attempts, 1, 0, 8,                                                     \
      "fresh attempts with stiffer speed/accel penalties after a v_max / a_max failure")           \
    X(double, backend_recovery_penalty_gain, 10.0, 1.0, 1.0e4,                                     \
      "speed and accel penalty weights are multiplied by this per recovery attempt")               \
    X(double, backend_sample_step_s, 0.01, 1.0e-4, 0.01, "validation and split sample step")       \
    X(int, backend_max_samples, 20000, 10, 10000000, "validation sample budget")                   \
    X(double, backend_speed_tolerance, 1.0e-3, 0.0, 1.0, "validation: |v| <= v_max + this")        \
    X(double, backend_accel_tolerance, 1.0e-3, 0.0, 1.0, "validation: |a| <= a_max + this")        \
    X(double, backend_corridor_tolerance_m, 1.0e-6, 0.0, 0.1,                                      \
      "validation: distance a sample may lie outside the corridor union")                          \
    X(double, backend_boundary_tolerance, 1.0e-6, 0.0, 0.1,                                        \
      "validation: boundary p, v, a mismatch, relative to max(1, |wanted|)")
