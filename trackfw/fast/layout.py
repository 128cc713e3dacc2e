"""The compiled cycle's vocabulary: kernel ids and the layout of its parameter vectors
and of the packed track table (plain constants, shared by the kernels and by the
components that declare their compiled kernel).

A component that has a compiled kernel returns a :class:`~trackfw.fast.spec.KernelSpec`
naming one of the ids below and the parameters the kernel needs, taken from its
validated fields; the tracker writes them at the offsets below into two vectors, ``ci``
(int64) and ``cf`` (float64), built once per tracker, sensor and measurement columns.
"""

from __future__ import annotations

#: the polar sensor's columns (trackfw.geometry.POLAR_COLUMNS), by their index in CI_MEAS
POLAR_RANGE, POLAR_AZIMUTH, POLAR_RANGE_RATE = 0, 1, 2

# -- kernel ids, per family ---------------------------------------------------------------
MOTION_CV, MOTION_CA, MOTION_CT, MOTION_STATIONARY, MOTION_IMM = 1, 2, 3, 4, 9
NOISE_SENSOR, NOISE_CONTINUOUS, NOISE_DISCRETE = 0, 1, 2
EGO_NONE, EGO_PAPER, EGO_EXACT = 0, 1, 2
SENSOR_LINEAR, SENSOR_POLAR, SENSOR_POLAR_UKF = 1, 2, 3   # the polar radar: EKF, UKF
COST_MAHALANOBIS, COST_NLL = 1, 2
COV_PREDICTED, COV_INNOVATION = 0, 1
GATE_CHI2, GATE_EUCLIDEAN = 1, 2
ASSOC_GNN, ASSOC_NN, ASSOC_PDA = 1, 2, 3
ORDER_AFTER, ORDER_BEFORE = 0, 1
MANAGER_PAPER, MANAGER_M_OF_N = 1, 2
VELOCITY_OVER_GROUND, VELOCITY_RELATIVE_RATE = 0, 1
#: the motion models' ``process_noise`` and the covariance choices, by name
NOISE_KINDS = {"sensor": NOISE_SENSOR, "continuous_white_noise": NOISE_CONTINUOUS,
               "discrete_white_noise": NOISE_DISCRETE}
COVARIANCE_KINDS = {"predicted": COV_PREDICTED, "innovation": COV_INNOVATION}

#: largest state, measurement, number of models and of error states the kernels handle
MAX_N, MAX_M, MAX_MODELS, MAX_ERR = 12, 4, 4, 8
#: the side of the per-track scratch matrices (one more row than the largest state)
SCRATCH = MAX_N + 1
#: error state laws (trackfw.sensors.errors) and frames
ERR_GAUSS_MARKOV, ERR_RANDOM_WALK = 1, 2
ERR_FRAME_SENSOR, ERR_FRAME_LINE_OF_SIGHT, ERR_FRAME_ANGULAR = 0, 1, 2

# -- ci: int64 configuration vector -------------------------------------------------------
CI_MOTION = 0        # MOTION_IMM, or the single model's kind
CI_N = 1             # state dimension n
CI_R = 2             # number of models of an IMM (0 for a single model)
CI_EGO = 3
CI_M = 4             # measurement dimension m
CI_COST = 5
CI_COST_COV = 6
CI_GATE = 7
CI_GATE_COV = 8
CI_ASSOC = 9
CI_ORDER = 10
CI_MANAGER = 11
CI_VELOCITY = 12
CI_DENSE_LIMIT = 13
CI_CONFIRM_HITS = 14
CI_CONFIRM_WINDOW = 15
CI_MAX_MISSES = 16
CI_BIRTH_STATUS = 17
CI_POS_X = 18        # measurement column of x (-1 if not measured)
CI_POS_Y = 19
CI_MEAS = 20         # MAX_M: index in s = [x, y, vx, vy] of each measurement column
CI_E = 24            # 4: state index of x, y, vx, vy
CI_PAIRS = 28        # 6: state indices of the planar pairs (x, y), (vx, vy), (ax, ay); -1
CI_MODELS = 34       # MAX_MODELS blocks of MODEL_INTS: kind, noise, k, k state indices
MODEL_INTS = 10
# the error states of every sensor (trackfw.motion.ErrorAugmented), D of them: their
# state indices and laws; and the reporting sensor's own (d of the D) in this lane
CI_ERR_D = CI_MODELS + MAX_MODELS * MODEL_INTS
CI_ERR_IDX = CI_ERR_D + 1        # MAX_ERR: state index of each error state
CI_ERR_KIND = CI_ERR_IDX + MAX_ERR   # MAX_ERR: ERR_GAUSS_MARKOV or ERR_RANDOM_WALK
CI_LERR_D = CI_ERR_KIND + MAX_ERR    # d: the reporting sensor's error states (0: none)
CI_LERR_J = CI_LERR_D + 1        # MAX_ERR: which of the D each one is
CI_LERR_COL = CI_LERR_J + MAX_ERR    # MAX_ERR: its measured column
CI_LERR_FRAME = CI_LERR_COL + MAX_ERR   # ERR_FRAME_*
CI_LERR_PAIRS = CI_LERR_FRAME + 1   # 2 x 4: (along, across) of the d, rows of x-, y-like
CI_REID = CI_LERR_PAIRS + 8   # M-of-N's re-identification of lost moving tracks: REID_*
CI_CONFIRM_GATE = CI_REID + 1   # M-of-N's confirmation gate: 1 on, 0 off
CI_SENSOR = CI_CONFIRM_GATE + 1   # SENSOR_LINEAR, or SENSOR_POLAR(_UKF) (CI_MEAS then
                     # holds the index in POLAR_COLUMNS of each measured column)
CI_ANGULAR = CI_SENSOR + 1   # measurement column of an angle (its innovation wrapped), -1
CI_LEN = CI_ANGULAR + 1

# CI_REID: off, the only lost track in the gate, or the mutually likeliest one
REID_OFF, REID_UNIQUE, REID_LIKELIEST = 0, 1, 2

# -- cf: float64 configuration vector -----------------------------------------------------
CF_GATE = 0          # chi-square threshold gamma, or the Euclidean distance (m)
CF_UNMEASURED_VAR = 1
CF_MAX_COAST_S = 2
CF_MIN_HIT_PROBABILITY = 3   # M-of-N's, with a soft association (PDA)
CF_UNMODELLED_VAR = 4
CF_AZIMUTH_VAR = 5   # the linear sensor's range-dependent cross-range noise (0: none)
CF_AZIMUTH_RATE_VAR = 6
CF_GATE_CAP = 7      # the chi-square gate's cap on the position distance, m (0: none)
CF_BIRTH_GATE = 8    # M-of-N's birth gate: chi-square threshold, 2 dof (0: none)
CF_BIRTH_GATE_MAX = 9  # its cap on the distance, m (0: none)
CF_R = 10            # MAX_M: diagonal of the sensor noise
CF_PS = CF_R + MAX_M   # MAX_N: diagonal of the sensor's P_S over the state
CF_BIRTH_VAR = CF_PS + MAX_N   # MAX_N: birth variance per state component (NaN: not set)
CF_PI = CF_BIRTH_VAR + MAX_N   # MAX_MODELS^2: IMM transition matrix, row major
CF_MU0 = CF_PI + MAX_MODELS * MAX_MODELS   # MAX_MODELS: IMM initial probabilities
CF_MODELS = CF_MU0 + MAX_MODELS   # MAX_MODELS blocks of MODEL_FLOATS: accel_noise_psd and a
                     # second noise parameter (CT: turn_rate_noise_psd; stationary: velocity_var)
MODEL_FLOATS = 2
CF_ERR_TAU = CF_MODELS + MAX_MODELS * MODEL_FLOATS   # MAX_ERR: Gauss-Markov time constant
CF_ERR_Q = CF_ERR_TAU + MAX_ERR      # MAX_ERR: its variance, or the walk's variance per s
CF_ERR_MU = CF_ERR_Q + MAX_ERR       # MAX_ERR: prior mean
CF_ERR_BIRTH = CF_ERR_MU + MAX_ERR   # MAX_ERR: birth variance (Sigma)
CF_LERR_MARGIN = CF_ERR_BIRTH + MAX_ERR   # the reporting sensor's association_margin
CF_REID_GAMMA = CF_LERR_MARGIN + 1   # its chi-square threshold (4 dof)
CF_REID_MIN_SPEED = CF_REID_GAMMA + 1   # m/s
CF_REPORT_COAST = CF_REID_MIN_SPEED + 1   # M-of-N's report_coast_s (with re-identification)
CF_REID_ACCEL = CF_REPORT_COAST + 1   # its manoeuvre's acceleration, m/s^2 (0: none)
CF_REID_STATIC_M = CF_REID_ACCEL + 1   # its distance for slow tracks, m (0: none)
CF_CONFIRM_MAX_SPEED = CF_REID_STATIC_M + 1   # M-of-N's confirmation gate's speed, m/s (0: any)
CF_MIN_RANGE = CF_CONFIRM_MAX_SPEED + 1   # the polar sensor's min_range_m
CF_PDA_CLUTTER = CF_MIN_RANGE + 1   # PDA's clutter_density
CF_PDA_PD = CF_PDA_CLUTTER + 1   # its detection_probability
CF_PDA_PG = CF_PDA_PD + 1   # its gate_probability
CF_UKF = CF_PDA_PG + 1   # 4: the polar UKF's weights Wm[0], Wc[0], the others' 1/(2c),
                         # and the spread c (sigma points at s +- sqrt(c) L[:, k])
CF_LEN = CF_UKF + 4

# -- the packed track table: one float64 and one int64 row per track ----------------------
# floats: x (n), P (n n), born_t, last_hit_t, mode_x (r n), mode_P (r n n), mode_prob (r)
# ints:   track_id, hits, misses, history, status
I_ID, I_HITS, I_MISSES, I_HISTORY, I_STATUS = 0, 1, 2, 3, 4
INT_WIDTH = 5


def float_width(n: int, r: int) -> int:
    """Columns of the float part of the packed table for state ``n`` and ``r`` models."""
    return n + n * n + 2 + r * (n + n * n + 1)
