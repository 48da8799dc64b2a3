// The one schema of run-time parameters: every name, type, default and range lives here, and
// both the Params struct and the parameter-file parser are generated from this list.
// X(type, name, default, min, max, description)
// Each module's entries live in its own file (params_<module>.hpp) and are listed here in order.
#pragma once

#include "params/params_backend.hpp"
#include "params/params_link.hpp"
#include "params/params_map.hpp"
#include "params/params_search.hpp"
#include "params/params_tracker.hpp"

#define KESTREL_PARAM_LIST(X) \
    KESTREL_PREDICT_PARAMS(X) \
    KESTREL_MAP_PARAMS(X)     \
    KESTREL_SEARCH_PARAMS(X)  \
    KESTREL_BACKEND_PARAMS(X) \
    KESTREL_TRACKER_PARAMS(X) \
    KESTREL_LINK_PARAMS(X)

#define KESTREL_PREDICT_PARAMS(X)                                                              \
    X(int, predict_degree, 5, 2, 7, "Bezier degree of the target prediction")                  \
    X(int, predict_window, 30, 3, 1000, "observations per fit (at most the board's queue)")    \
    X(double, predict_time_weight, 1.2, 0.0, 1000.0, "k_t in w_i = tanh(k_t / (t_L - t_i))")   \
    X(double, predict_regularizer_weight, 15.0, 0.0, 1.0e6, "w_p on L * int |B''|^2")          \
    X(double, predict_horizon_s, 2.5, 0.05, 10.0, "prediction horizon t_p - t_L in seconds")   \
    X(double, predict_max_speed, 5.0, 0.1, 100.0, "v_mp: target speed bound per axis, m/s")    \
    X(double, predict_max_accel, 5.0, 0.1, 100.0, "a_mp: target accel bound per axis, m/s^2")  \
    X(double, predict_future_speed_weight, 0.0, 0.0, 1.0e6,                                    \
      "w_v on L * int_{t_L}^{t_p} |B'|^2 (0: the paper's cost)")                               \
    X(bool, predict_pin_latest, false, 0, 1, "force the curve through the newest observation") \
    X(int, predict_qp_max_iterations, 60, 1, 10000, "active-set iteration budget per axis")    \
    X(double, predict_outlier_speed, 12.0, 0.1, 1000.0,                                        \
      "gate: allowed speed off the prediction, m/s")                                           \
    X(double, predict_outlier_margin_m, 3.0, 0.0, 1000.0,                                      \
      "gate: allowed distance at zero elapsed time")                                           \
    X(int, predict_outlier_reset_count, 5, 1, 1000,                                            \
      "consecutive outliers that restart the window")                                          \
    X(double, predict_max_gap_s, 1.0, 0.05, 60.0,                                              \
      "a longer gap between observations restarts the window")                                 \
    X(double, predict_kf_accel_noise, 4.0, 1.0e-6, 1.0e6,                                      \
      "KF baselines: white-acceleration density, m^2/s^3")                                     \
    X(double, predict_kf_meas_sigma_m, 0.3, 1.0e-6, 100.0,                                     \
      "KF baselines: observation noise sigma, m")
