/* The control step of afsmc, for the one design in afsmc_design.h.
 *
 * A line-for-line port of the compiled step afsmc simulates with (afsmc/control/kernels/law.py:
 * prepare, the RNEA, react) and of the sensor's estimators (afsmc/simulation/sensor.py), with
 * the same operations in the same order, so that a step here gives the numbers of the Python
 * step to rounding. Real-time safe: no allocation, no I/O, no locks, no recursion; the state
 * is the caller's afsmc_state and the design is constant data. */
#include <math.h>
#include <stddef.h>

#include "afsmc.h"
#include "afsmc_design.h"

#define NV AFSMC_NV

/* ---- numpy's sign and clip ---------------------------------------------------------------- */

static double sign_of(double v)
{
    if (v > 0.0) {
        return 1.0;
    }
    if (v < 0.0) {
        return -1.0;
    }
    return v == 0.0 ? 0.0 : v; /* numpy's sign: NaN stays NaN */
}

/* min(max(x, low), high) as Python and numpy compute it: NaN stays NaN. */
static double clip(double x, double low, double high)
{
    return x < low ? low : (x > high ? high : x);
}

/* ---- the reference: home + factor * (offset + amplitude * m(t)) -------------------------- */

static void motion(double t, double m[3])
{
    if (TRAJECTORY == TRAJECTORY_COSINE) {
        const double w = MOTION_A;
        const double c = cos(w * t);
        m[0] = c;
        m[1] = -w * sin(w * t);
        m[2] = -w * w * c;
        return;
    }
    if (TRAJECTORY == TRAJECTORY_QUINTIC) { /* rest to rest over MOTION_A [s] from MOTION_B [s] */
        const double duration = MOTION_A, t0 = MOTION_B;
        const double x = clip((t - t0) / duration, 0.0, 1.0);
        m[0] = pow(x, 3.0) * (10.0 - 15.0 * x + 6.0 * x * x);
        m[1] = 30.0 * x * x * pow(1.0 - x, 2.0) / duration;
        m[2] = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (duration * duration);
        return;
    }
    {
        const double k = MOTION_B, w = MOTION_A;
        const double c = cos(w * t), s = sin(w * t);
        const double th = tanh(k * c);
        const double sech2 = 1.0 - th * th;
        const double x_dot = -k * w * s;
        const double x_ddot = -k * w * w * c;
        m[0] = th;
        m[1] = sech2 * x_dot;
        m[2] = sech2 * x_ddot - 2.0 * th * sech2 * x_dot * x_dot;
    }
}

void afsmc_reference(double t, double *q_d, double *dq_d, double *ddq_d)
{
    double m[3];
    int j;
    motion(t, m);
    for (j = 0; j < NV; ++j) {
        const double a = AMPLITUDE[j], factor = FACTOR[j];
        double q = factor * (OFFSET[j] + a * m[0]);
        if (HOMED) {
            q = HOME[j] + q;
        }
        q_d[j] = q;
        dq_d[j] = factor * (a * m[1]);
        ddq_d[j] = factor * (a * m[2]);
    }
}

/* ---- the reaching law ---------------------------------------------------------------------- */

/* The compiled two-input fuzzy grid: bilinear-in-min interpolation of the corner outputs. */
static double grid(const double shape[6], const double (*cells)[4], double x, double y)
{
    const int nx = (int)shape[4], ny = (int)shape[5];
    double u = (x - shape[0]) * shape[1];
    double w = (y - shape[2]) * shape[3];
    int i, k;
    double f, g, f1, g1, w00, w01, w10, w11;
    const double *corners;
    u = u < 0.0 ? 0.0 : (u > nx - 1.0 ? nx - 1.0 : u);
    w = w < 0.0 ? 0.0 : (w > ny - 1.0 ? ny - 1.0 : w);
    i = u > 0.0 ? (int)u : 0; /* NaN (a diverged state) indexes the first cell */
    k = w > 0.0 ? (int)w : 0;
    i = i < nx - 2 ? i : nx - 2;
    k = k < ny - 2 ? k : ny - 2;
    f = u - i;
    g = w - k;
    f1 = 1.0 - f;
    g1 = 1.0 - g;
    corners = cells[k * (nx - 1) + i];
    w00 = f1 < g1 ? f1 : g1;
    w01 = f < g1 ? f : g1;
    w10 = f1 < g ? f1 : g;
    w11 = f < g ? f : g;
    return (w00 * corners[0] + w01 * corners[1] + w10 * corners[2] + w11 * corners[3]) /
           (w00 + w01 + w10 + w11);
}

/* ---- the control law: surface, a_ref, u_eq = RNEA(q, dq, a_ref), reaching torque ---------- */

static void control(afsmc_state *state, double t, const double *q, const double *dq, const double *q_d,
                    const double *dq_d, const double *ddq_d, afsmc_output *out)
{
    double a_ref[NV], u_eq[NV];
    const int started = state->started;
    const double h = t - state->last_t;
    const double coefficient = h / (RATE_FILTER + h);
    double law_h = 0.0, law_coefficient = 0.0, chatter_coefficient = 0.0;
    int stepped = 0, filtered = 0, j;
    for (j = 0; j < NV; ++j) {
        const double e = q_d[j] - q[j];
        const double de = dq_d[j] - dq[j];
        const double kp = KP[j], ki = KI[j], kd = KD[j];
        double s;
        if (!started) {
            s = kp * e + kd * de;
        } else {
            state->integral[j] += e * h;
            s = kp * e + ki * state->integral[j] + kd * de;
            if (h > 0.0) {
                const double rate = state->rate[j];
                state->rate[j] = rate + coefficient * ((s - state->last_s[j]) / h - rate);
            }
        }
        state->last_s[j] = s;
        state->e[j] = e;
        state->de[j] = de;
        out->s[j] = s;
        a_ref[j] = ddq_d[j] + (kp * de + ki * e) / kd;
        if (KIND == KIND_CTC) { /* computed torque: its feedback (omega / K_d) s rides in the acceleration */
            a_ref[j] = a_ref[j] + GAIN[j] * s;
        }
    }
    state->last_t = t;
    state->started = 1;
    afsmc_rnea(q, dq, a_ref, u_eq);
    if (KIND >= KIND_AFSMC) { /* AFSMC, STA and DOB keep the reaching law's own clock */
        law_h = t - state->law_t;
        stepped = state->law_started;
        filtered = stepped && GAIN_FILTER != 0.0;
        law_coefficient = law_h / (GAIN_FILTER + law_h);
        chatter_coefficient = law_h / (CHATTER_FILTER + law_h);
        state->law_t = t;
        state->law_started = 1;
    }
    for (j = 0; j < NV; ++j) {
        const double s = out->s[j];
        double gain, u_r;
        if (KIND == KIND_CTC) {
            gain = 0.0;
            u_r = 0.0;
        } else if (KIND == KIND_STA) {
            const double sign = sign_of(s);
            double v;
            if (stepped) {
                state->law_state[j] += law_h * INTEGRAL_GAIN[j] * sign;
            }
            v = state->law_state[j];
            u_r = GAIN[j] * sqrt(fabs(s)) * sign + v;
            gain = fabs(v);
        } else if (KIND == KIND_DOB) {
            double estimate;
            if (!stepped) {
                state->law_state[j] = INJECTION[j] * s;
            } else {
                const double pushed = state->last_u[j] + state->estimate[j];
                state->law_state[j] -= law_h * BANDWIDTH[j] * pushed;
            }
            estimate = state->law_state[j] - INJECTION[j] * s;
            u_r = GAIN[j] * clip(s * INV_LAYER[j], -1.0, 1.0) - estimate;
            state->estimate[j] = estimate;
            state->last_u[j] = u_r;
            gain = fabs(estimate) + GAIN[j];
        } else if (KIND == KIND_SMC) {
            gain = GAIN[j];
            u_r = gain * sign_of(s);
        } else if (KIND == KIND_SMC_BL) {
            gain = GAIN[j];
            u_r = gain * clip(s * INV_LAYER[j], -1.0, 1.0);
        } else {
            const double x = s * INV_S[j];
            const double y = state->rate[j] * INV_RATE[j];
            if (KIND == KIND_FSMC) {
                gain = GAIN[j];
            } else {
                const double e = state->e[j] * INV_E[j];
                /* the frontier supervisor's second input is the chattering c, Table 2's the error rate */
                const double second = CHATTERING ? state->chatter[j] * INV_C[j] : state->de[j] * INV_DE[j];
                const double sup = grid(SUPERVISOR_GRID, SUPERVISOR_CELLS, e, second);
                double target = LOW[j] + SPAN[j] * sup;
                if (filtered) {
                    const double previous = state->filtered[j];
                    target = previous + law_coefficient * (target - previous);
                }
                state->filtered[j] = target;
                gain = target;
            }
            u_r = gain * grid(REACHING_GRID, REACHING_CELLS, x, y);
            if (KIND == KIND_AFSMC && CHATTERING) { /* c low-passes |u_r - its last value| / h */
                if (stepped && law_h > 0.0) {
                    const double rate = fabs(u_r - state->last_u[j]) / law_h;
                    const double c = state->chatter[j];
                    state->chatter[j] = c + chatter_coefficient * (rate - c);
                }
                state->last_u[j] = u_r;
            }
        }
        out->gain[j] = gain;
        out->u_r[j] = u_r;
        out->tau[j] = u_eq[j] + u_r;
    }
}

/* ---- the sensor side: the velocity estimate, the delayed torques, the observer's prediction -- */

/* One period of the nominal model under tau plus the estimated unmodelled acceleration ramp. */
static void predict(double x[4][NV], const double *tau)
{
    const double h = CONTROL_DT;
    const double half = 0.5 * h * h, sixth = h * h * h / 6.0;
    double a[NV];
    int j;
    afsmc_aba(x[0], x[1], tau, a);
    for (j = 0; j < NV; ++j) {
        const double acceleration = a[j] + x[2][j];
        const double q = x[0][j], v = x[1][j], d = x[2][j], rate = x[3][j];
        x[0][j] = q + h * v + half * acceleration + sixth * rate;
        x[1][j] = v + h * acceleration + half * rate;
        x[2][j] = d + h * rate;
    }
}

static const double *sent(const afsmc_state *state, int age)
{
    return state->sent[(state->oldest + age) % AFSMC_DELAY_SLOTS];
}

/* The state handed to the control law from the measured positions (and velocities). */
static void measure(afsmc_state *state, const double *q, const double *dq, double *q_c, double *dq_c)
{
    int j, k;
    if (VELOCITY == VELOCITY_MEASURED) {
        for (j = 0; j < NV; ++j) {
            q_c[j] = q[j];
            dq_c[j] = dq[j];
        }
    } else if (VELOCITY == VELOCITY_DIFFERENCE) {
        for (j = 0; j < NV; ++j) {
            const double raw = (q[j] - state->previous_q[j]) / CONTROL_DT;
            state->velocity[j] = state->velocity[j] + ALPHA[j] * (raw - state->velocity[j]);
            state->previous_q[j] = q[j];
            q_c[j] = q[j];
            dq_c[j] = state->velocity[j];
        }
    } else {
        double x[4][NV];
        if (state->sensed) {
            predict(state->observed, state->applied);
        }
        state->sensed = 1;
        for (j = 0; j < NV; ++j) {
            const double innovation = q[j] - state->observed[0][j];
            for (k = 0; k < 4; ++k) {
                state->observed[k][j] = state->observed[k][j] + OBSERVER_GAIN[k][j] * innovation;
            }
        }
        for (k = 0; k < 4; ++k) {
            for (j = 0; j < NV; ++j) {
                x[k][j] = state->observed[k][j];
            }
        }
        for (k = 0; k < state->pending; ++k) {
            predict(x, sent(state, k));
        }
        for (j = 0; j < NV; ++j) {
            q_c[j] = x[0][j];
            dq_c[j] = x[1][j];
        }
    }
    state->lead = afsmc_lead(state);
}

/* Remember the command just sent; the one applied now is DELAY commands older (the first until then). */
static void remember(afsmc_state *state, const double *tau)
{
    int j;
    if (DELAY == 0) {
        for (j = 0; j < NV; ++j) {
            state->applied[j] = tau[j];
        }
        return;
    }
    {
        double *slot = state->sent[(state->oldest + state->pending) % AFSMC_DELAY_SLOTS];
        for (j = 0; j < NV; ++j) {
            slot[j] = tau[j];
        }
        state->pending += 1;
        for (j = 0; j < NV; ++j) {
            state->applied[j] = sent(state, 0)[j];
        }
        if (state->pending > DELAY) {
            state->oldest = (state->oldest + 1) % AFSMC_DELAY_SLOTS;
            state->pending -= 1;
        }
    }
}

static void step(afsmc_state *state, double t, const double *q, const double *dq, const double *q_d,
                 const double *dq_d, const double *ddq_d, afsmc_output *out)
{
    double q_c[NV], dq_c[NV], reference[3][NV];
    int j;
    measure(state, q, dq, q_c, dq_c);
    if (q_d == NULL) {
        afsmc_reference(t + state->lead, reference[0], reference[1], reference[2]);
        q_d = reference[0];
        dq_d = reference[1];
        ddq_d = reference[2];
    }
    control(state, t + state->lead, q_c, dq_c, q_d, dq_d, ddq_d, out);
    if (TORQUE_LIMITS) {
        for (j = 0; j < NV; ++j) {
            out->tau[j] = clip(out->tau[j], -EFFORT[j], EFFORT[j]);
        }
    }
    remember(state, out->tau);
}

/* ---- the API ------------------------------------------------------------------------------- */

/* 1 when the NV values at x are finite (NULL: when they are not read). */
static int finite_or_unread(const double *x, int read)
{
    int j;
    if (!read) {
        return 1;
    }
    if (x == NULL) {
        return 0;
    }
    for (j = 0; j < NV; ++j) {
        if (!isfinite(x[j])) {
            return 0;
        }
    }
    return 1;
}

/* The error of a call: a state of another layout or library, or an input that is not finite
 * (dq where `velocity` says it is read, the reference where `given` says it is read). */
static int checked(const afsmc_state *state, double t, const double *q, const double *dq, int velocity,
                   int given, const double *q_d, const double *dq_d, const double *ddq_d)
{
    if (state == NULL || state->version != AFSMC_STATE_VERSION || state->library != AFSMC_LIBRARY) {
        return AFSMC_ERROR_STATE;
    }
    if (!isfinite(t) || !finite_or_unread(q, 1) || !finite_or_unread(dq, velocity) ||
        !finite_or_unread(q_d, given) || !finite_or_unread(dq_d, given) || !finite_or_unread(ddq_d, given)) {
        return AFSMC_ERROR_INPUT;
    }
    return AFSMC_OK;
}

int afsmc_init(afsmc_state *state)
{
    if (state == NULL) {
        return AFSMC_ERROR_STATE;
    }
    state->version = AFSMC_STATE_VERSION;
    state->library = AFSMC_LIBRARY;
    afsmc_reset(state, NULL, NULL);
    return AFSMC_OK;
}

void afsmc_reset(afsmc_state *state, const double *q0, const double *dq0)
{
    int j, k;
    state->started = 0;
    state->last_t = 0.0;
    state->law_started = 0;
    state->law_t = 0.0;
    state->sensed = 0;
    state->pending = 0;
    state->oldest = 0;
    state->lead = 0.0;
    for (j = 0; j < NV; ++j) {
        const double q = q0 == NULL ? START[j] : q0[j];
        const double v = dq0 == NULL ? 0.0 : dq0[j];
        state->integral[j] = state->rate[j] = state->last_s[j] = 0.0;
        state->e[j] = state->de[j] = 0.0;
        state->filtered[j] = state->law_state[j] = state->estimate[j] = state->last_u[j] = 0.0;
        state->chatter[j] = 0.0;
        state->previous_q[j] = q;
        state->velocity[j] = v;
        state->observed[0][j] = q;
        state->observed[1][j] = v;
        state->observed[2][j] = state->observed[3][j] = 0.0;
        state->applied[j] = 0.0;
        for (k = 0; k < AFSMC_DELAY_SLOTS; ++k) {
            state->sent[k][j] = 0.0;
        }
    }
}

size_t afsmc_state_size(void)
{
    return sizeof(afsmc_state);
}

double afsmc_lead(const afsmc_state *state)
{
    return VELOCITY == VELOCITY_OBSERVER ? state->pending * CONTROL_DT : 0.0;
}

int afsmc_control(afsmc_state *state, double t, const double *q, const double *dq, afsmc_output *out)
{
    double reference[3][NV];
    const int error = checked(state, t, q, dq, 1, 0, NULL, NULL, NULL);
    if (error != AFSMC_OK) {
        return error;
    }
    afsmc_reference(t, reference[0], reference[1], reference[2]);
    control(state, t, q, dq, reference[0], reference[1], reference[2], out);
    return AFSMC_OK;
}

int afsmc_control_reference(afsmc_state *state, double t, const double *q, const double *dq,
                            const double *q_d, const double *dq_d, const double *ddq_d, afsmc_output *out)
{
    const int error = checked(state, t, q, dq, 1, 1, q_d, dq_d, ddq_d); /* the law reads them */
    if (error != AFSMC_OK) {
        return error;
    }
    control(state, t, q, dq, q_d, dq_d, ddq_d, out);
    return AFSMC_OK;
}

int afsmc_step(afsmc_state *state, double t, const double *q, const double *dq, afsmc_output *out)
{
    const int error = checked(state, t, q, dq, VELOCITY == VELOCITY_MEASURED, 0, NULL, NULL, NULL);
    if (error != AFSMC_OK) {
        return error;
    }
    step(state, t, q, dq, NULL, NULL, NULL, out);
    return AFSMC_OK;
}

int afsmc_step_reference(afsmc_state *state, double t, const double *q, const double *dq, const double *q_d,
                         const double *dq_d, const double *ddq_d, afsmc_output *out)
{
    /* q_d NULL: the scenario's reference (step's rule) */
    const int error = checked(state, t, q, dq, VELOCITY == VELOCITY_MEASURED, q_d != NULL, q_d, dq_d, ddq_d);
    if (error != AFSMC_OK) {
        return error;
    }
    step(state, t, q, dq, q_d, dq_d, ddq_d, out);
    return AFSMC_OK;
}
