/* afsmc_loop: the exported controller at its fixed rate against a robot over UDP.
 *
 * Every AFSMC_CONTROL_DT the loop wakes at an absolute deadline (clock_nanosleep on
 * CLOCK_MONOTONIC, SCHED_FIFO and locked memory where the system allows them), takes the
 * robot's latest joint state, runs afsmc_step and sends the torque. The robot answers each
 * command with its next state (afsmc serve-robot is the simulated one; a real robot needs a
 * thin adapter speaking the two datagrams below). A cycle waits for the robot's state of this
 * period up to --wait of the period (then it steps on the last state it has: a "late state"),
 * and misses its deadline when its torque leaves after the next period has begun. At the end
 * it prints the deadline misses, the distribution (p50, p99, max) of the wake-up latency, of
 * the wait for the robot, of afsmc_step and of the whole cycle, and the tracking error it
 * measured on fresh states from --settle on, then one line of JSON with the same numbers.
 *
 * Datagrams (host byte order, packed):
 *   to the robot:   uint32 magic 'AFSC' (0x43534641), uint32 kind (0 start, 1 torque, 2 stop),
 *                   uint64 sequence, double tau[AFSMC_NV] [N m]
 *   from the robot: uint32 magic 'AFSS' (0x53534641), uint32 nv, uint64 sequence, double t [s],
 *                   double q[AFSMC_NV] [rad], double dq[AFSMC_NV] [rad/s]
 * The robot answers "start" with its state of sequence 0 and the torque of sequence k with its
 * state of sequence k + 1, one period later; a robot of another joint count may answer with the
 * first 16 bytes of a state alone (its nv), which the loop reports.
 *
 * Usage: afsmc_loop [--host 127.0.0.1] [--port 5005] [--duration 10] [--priority 80]
 *                   [--wait 0.9] [--settle S] [--bench N]
 * --host is an IPv4 address; --settle defaults to half the duration; --priority 0 keeps the
 * default scheduler; --bench N only times N steps (no robot). The loop stops (exit 1) when the
 * robot has another joint count or steps at another period than AFSMC_CONTROL_DT, and when
 * afsmc_step refuses a state (AFSMC_ERROR_INPUT: not finite).
 */
#include <arpa/inet.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <netinet/in.h>
#include <sched.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include "afsmc.h"

#define NV AFSMC_NV
#define COMMAND_MAGIC 0x43534641u
#define STATE_MAGIC 0x53534641u
#define KIND_START 0u
#define KIND_TORQUE 1u
#define KIND_STOP 2u
#define COMMAND_BYTES (16 + 8 * NV)
#define STATE_BYTES (24 + 16 * NV)

typedef struct options {
    const char *host;
    int port;
    double duration, settle, wait;
    int priority;
    long bench;
} options;

typedef struct robot_state {
    uint64_t sequence;
    double t, q[NV], dq[NV];
} robot_state;

static int64_t nanoseconds(const struct timespec *t)
{
    return (int64_t)t->tv_sec * 1000000000 + t->tv_nsec;
}

static void advance(struct timespec *t, int64_t ns)
{
    int64_t total = nanoseconds(t) + ns;
    t->tv_sec = (time_t)(total / 1000000000);
    t->tv_nsec = (long)(total % 1000000000);
}

static int64_t now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return nanoseconds(&t);
}

static int compare(const void *a, const void *b)
{
    const int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

/* p-th percentile (nearest rank) of n sorted values. */
static int64_t percentile(const int64_t *sorted, long n, double p)
{
    long rank = (long)ceil(p / 100.0 * (double)n);
    if (rank < 1) {
        rank = 1;
    }
    return n == 0 ? 0 : sorted[rank - 1];
}

#define USAGE                                                                                            \
    "usage: afsmc_loop [--host 127.0.0.1] [--port 5005] [--duration 10] [--priority 80] [--wait 0.9]\n"   \
    "                  [--settle DURATION/2] [--bench N]\n"

/* The flags that take a value, as USAGE lists them. */
static const char *const FLAGS[] = {"--host", "--port", "--duration", "--priority", "--wait", "--settle", "--bench"};

/* 1 when ``flag`` is one of FLAGS. */
static int known(const char *flag)
{
    size_t k;
    for (k = 0; k < sizeof FLAGS / sizeof FLAGS[0]; ++k) {
        if (strcmp(flag, FLAGS[k]) == 0) {
            return 1;
        }
    }
    return 0;
}

/* The number a flag's value spells, if it is ``what`` (low <= x < high, whole if asked); 0 with a
   message naming the flag, what it must be and the value if it is not. */
static int number(const char *flag, const char *value, double low, double high, int whole, const char *what,
                  double *out)
{
    char *end;
    errno = 0;
    *out = strtod(value, &end);
    if (end == value || *end != '\0' || errno != 0 || !(*out >= low && *out < high) ||
        (whole && *out != floor(*out))) {
        fprintf(stderr, "afsmc_loop: %s must be %s; got %s\n", flag, what, value);
        return 0;
    }
    return 1;
}

/* 0 to run, 1 after --help, -1 on a bad option (its message printed, naming the flag). */
static int parse(int argc, char **argv, options *o)
{
    struct in_addr host;
    double x;
    int i, ok;
    o->host = "127.0.0.1";
    o->port = 5005;
    o->duration = 10.0;
    o->settle = -1.0;
    o->priority = 80;
    o->wait = 0.9;
    o->bench = 0;
    for (i = 1; i < argc; ++i) {
        const char *flag = argv[i];
        const char *value = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(flag, "--help") == 0 || strcmp(flag, "-h") == 0) {
            fputs(USAGE, stdout);
            return 1;
        }
        if (!known(flag)) {
            fprintf(stderr, "afsmc_loop: unknown option %s (--help lists them)\n", flag);
            return -1;
        }
        if (value == NULL) {
            fprintf(stderr, "afsmc_loop: %s needs a value\n", flag);
            return -1;
        }
        ok = 1;
        if (strcmp(flag, "--host") == 0) {
            o->host = value;
            if (inet_pton(AF_INET, value, &host) != 1) {
                fprintf(stderr, "afsmc_loop: --host must be an IPv4 address such as 127.0.0.1; got %s\n",
                        value);
                ok = 0;
            }
        } else if (strcmp(flag, "--port") == 0) {
            ok = number(flag, value, 1, 65536, 1, "a port in 1-65535", &x);
            o->port = (int)x;
        } else if (strcmp(flag, "--duration") == 0) {
            ok = number(flag, value, DBL_MIN, HUGE_VAL, 0, "a positive number of seconds", &o->duration);
        } else if (strcmp(flag, "--settle") == 0) {
            ok = number(flag, value, 0, HUGE_VAL, 0, "a number of seconds >= 0", &o->settle);
        } else if (strcmp(flag, "--wait") == 0) {
            ok = number(flag, value, 0, 1, 0, "a share of the period in [0, 1)", &o->wait);
        } else if (strcmp(flag, "--priority") == 0) {
            ok = number(flag, value, 0, 100, 1, "a whole number in 0-99 (0: the normal scheduler)", &x);
            o->priority = (int)x;
        } else { /* --bench, the last of FLAGS */
            ok = number(flag, value, 0, 1e15, 1, "a whole number of steps >= 0", &x);
            o->bench = (long)x;
        }
        if (!ok) {
            return -1;
        }
        ++i;
    }
    if (o->settle < 0.0) {
        o->settle = 0.5 * o->duration;
    }
    return 0;
}

/* SCHED_FIFO at the given priority and locked memory, where the system allows them. */
static void real_time(int priority, char *scheduler, size_t size)
{
    struct sched_param parameter;
    if (priority <= 0) {
        snprintf(scheduler, size, "SCHED_OTHER (--priority 0)");
        return;
    }
    memset(&parameter, 0, sizeof parameter);
    parameter.sched_priority = priority;
    if (sched_setscheduler(0, SCHED_FIFO, &parameter) == 0) {
        snprintf(scheduler, size, "SCHED_FIFO %d", priority);
    } else {
        snprintf(scheduler, size, "SCHED_OTHER (SCHED_FIFO refused: %s)", strerror(errno));
    }
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
        fprintf(stderr, "afsmc_loop: memory not locked (%s)\n", strerror(errno));
    }
}

static void send_command(int sock, uint32_t kind, uint64_t sequence, const double *tau)
{
    unsigned char packet[COMMAND_BYTES];
    const uint32_t magic = COMMAND_MAGIC;
    double zero[NV];
    memset(zero, 0, sizeof zero);
    memcpy(packet, &magic, 4);
    memcpy(packet + 4, &kind, 4);
    memcpy(packet + 8, &sequence, 8);
    memcpy(packet + 16, tau == NULL ? zero : tau, 8 * NV);
    if (send(sock, packet, sizeof packet, 0) < 0) {
        /* the robot is gone or not there yet: the next state will tell */
    }
}

/* The joint count of the last robot state that had another than AFSMC_NV (0: none came). */
static uint32_t foreign_nv = 0;

/* Take every datagram waiting (until the monotonic time `until` [ns] for a fresh one), keeping the
 * newest valid state. Returns 1 if a state of sequence >= wanted is in *state. */
static int receive(int sock, robot_state *state, uint64_t wanted, int64_t until)
{
    unsigned char packet[STATE_BYTES];
    int fresh = 0;
    for (;;) {
        ssize_t got;
        uint32_t magic, nv;
        uint64_t sequence;
        const int64_t left = fresh ? 0 : until - now_ns();
        struct timeval timeout;
        fd_set ready;
        FD_ZERO(&ready);
        FD_SET(sock, &ready);
        timeout.tv_sec = 0;
        timeout.tv_usec = left > 0 ? (long)(left / 1000) : 0;
        if (left >= 1000000000) {
            timeout.tv_sec = (time_t)(left / 1000000000);
            timeout.tv_usec = (long)(left % 1000000000 / 1000);
        }
        if (select(sock + 1, &ready, NULL, NULL, &timeout) <= 0) {
            if (fresh || now_ns() >= until) {
                return fresh;
            }
            continue;
        }
        got = recv(sock, packet, sizeof packet, 0);
        if (got < 8) {
            continue;
        }
        memcpy(&magic, packet, 4);
        memcpy(&nv, packet + 4, 4);
        if (magic == STATE_MAGIC && nv != NV) {
            foreign_nv = nv;
        }
        if (got != (ssize_t)sizeof packet || magic != STATE_MAGIC || nv != NV) {
            continue;
        }
        memcpy(&sequence, packet + 8, 8);
        if (sequence < state->sequence) {
            continue;
        }
        state->sequence = sequence;
        memcpy(&state->t, packet + 16, 8);
        memcpy(state->q, packet + 24, 8 * NV);
        memcpy(state->dq, packet + 24 + 8 * NV, 8 * NV);
        fresh = fresh || sequence >= wanted;
    }
}

/* Commands after which the robot's clock is held to the period, and how far from it it may be, of
 * the time elapsed: a robot stepping at another rate (a factor of 2 or 10) is stopped within a few
 * periods, one whose clock drifts (ppm) or stamps measured times with jitter is not. */
#define PERIOD_CHECK_AFTER 10
#define PERIOD_TOLERANCE 0.1

/* 1 when the robot's clock has moved by about AFSMC_CONTROL_DT per command since `start` [s]. */
static int on_period(double start, const robot_state *state)
{
    const double elapsed = (double)state->sequence * AFSMC_CONTROL_DT;
    return state->sequence < PERIOD_CHECK_AFTER || fabs(state->t - start - elapsed) <= PERIOD_TOLERANCE * elapsed;
}

static void print_times(const char *name, int64_t *values, long n, FILE *out)
{
    qsort(values, (size_t)n, sizeof *values, compare);
    fprintf(out, "%-22s %10.1f %10.1f %10.1f\n", name, percentile(values, n, 50.0) / 1e3,
            percentile(values, n, 99.0) / 1e3, n ? values[n - 1] / 1e3 : 0.0);
}

static void json_times(const char *name, const int64_t *sorted, long n)
{
    printf("\"%s\": {\"p50\": %lld, \"p99\": %lld, \"max\": %lld}, ", name,
           (long long)percentile(sorted, n, 50.0), (long long)percentile(sorted, n, 99.0),
           (long long)(n ? sorted[n - 1] : 0));
}

/* --bench N: N steps on states along the reference, timed with the monotonic clock. */
static int bench(long n)
{
    static afsmc_state state;
    afsmc_output out;
    double q[NV], dq[NV], ddq[NV];
    int64_t start, elapsed;
    long k;
    int j;
    afsmc_init(&state);
    afsmc_reference(0.0, q, dq, ddq);
    afsmc_reset(&state, q, dq);
    start = now_ns();
    for (k = 0; k < n; ++k) {
        const double t = k * AFSMC_CONTROL_DT;
        afsmc_reference(t, q, dq, ddq);
        for (j = 0; j < NV; ++j) {
            q[j] += 1e-3;
        }
        afsmc_step(&state, t, q, dq, &out);
    }
    elapsed = now_ns() - start;
    printf("{\"bench_steps\": %ld, \"ns_per_step\": %.1f, \"tau0\": %.17g}\n", n, (double)elapsed / (double)n,
           out.tau[0]);
    return 0;
}

int main(int argc, char **argv)
{
    static afsmc_state controller;
    options o;
    robot_state robot;
    afsmc_output out;
    struct sockaddr_in address;
    struct timespec deadline;
    char scheduler[128];
    const int64_t period = (int64_t)llround(AFSMC_CONTROL_DT * 1e9);
    long cycles, k, misses = 0, late = 0, settled = 0;
    int64_t *wake, *wait, *step, *cycle;
    double worst[NV], squares[NV], t, start;
    int sock = -1, status = 1, j;

    switch (parse(argc, argv, &o)) {
    case 0:
        break;
    case 1:
        return 0;
    default:
        return 2;
    }
    if (o.bench > 0) {
        return bench(o.bench);
    }
    cycles = (long)llround(o.duration / AFSMC_CONTROL_DT);
    wake = malloc(sizeof *wake * (size_t)cycles);
    wait = malloc(sizeof *wait * (size_t)cycles);
    step = malloc(sizeof *step * (size_t)cycles);
    cycle = malloc(sizeof *cycle * (size_t)cycles);
    if (wake == NULL || wait == NULL || step == NULL || cycle == NULL) {
        fprintf(stderr, "afsmc_loop: no memory for %ld cycles\n", cycles);
        goto done;
    }
    sock = socket(AF_INET, SOCK_DGRAM, 0);
    memset(&address, 0, sizeof address);
    address.sin_family = AF_INET;
    address.sin_port = htons((uint16_t)o.port);
    inet_pton(AF_INET, o.host, &address.sin_addr); /* parse checked it */
    if (sock < 0 || connect(sock, (struct sockaddr *)&address, sizeof address) != 0) {
        fprintf(stderr, "afsmc_loop: cannot reach %s:%d (%s)\n", o.host, o.port, strerror(errno));
        goto done;
    }
    memset(&robot, 0, sizeof robot);
    send_command(sock, KIND_START, 0, NULL);
    if (!receive(sock, &robot, 0, now_ns() + 2000000000)) {
        if (foreign_nv != 0) {
            fprintf(stderr, "afsmc_loop: the robot at %s:%d has %u joints; this controller has %d\n", o.host,
                    o.port, (unsigned)foreign_nv, NV);
        } else {
            fprintf(stderr, "afsmc_loop: no state from the robot at %s:%d within 2 s\n", o.host, o.port);
        }
        goto done;
    }
    start = robot.t;
    real_time(o.priority, scheduler, sizeof scheduler);
    afsmc_init(&controller);
    afsmc_reset(&controller, robot.q, robot.dq);
    for (j = 0; j < NV; ++j) {
        worst[j] = squares[j] = 0.0;
    }
    t = robot.t;
    clock_gettime(CLOCK_MONOTONIC, &deadline);
    for (k = 0; k < cycles; ++k) {
        int64_t woke, received, stepped, sent;
        int fresh = 1;
        advance(&deadline, period);
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, NULL) == EINTR) {
        }
        woke = now_ns();
        wake[k] = woke - nanoseconds(&deadline);
        if (k > 0) {
            fresh = receive(sock, &robot, (uint64_t)k, nanoseconds(&deadline) + (int64_t)(o.wait * period));
        }
        received = now_ns();
        t = fresh ? robot.t : t + AFSMC_CONTROL_DT; /* on a stale state the clock still moves on */
        late += !fresh;
        if (fresh && !on_period(start, &robot)) {
            send_command(sock, KIND_STOP, (uint64_t)k, NULL);
            fprintf(stderr, "afsmc_loop: the robot steps %.6g s per command; this controller's period is %.6g s\n",
                    (robot.t - start) / (double)robot.sequence, AFSMC_CONTROL_DT);
            goto done;
        }
        if (afsmc_step(&controller, t, robot.q, robot.dq, &out) != AFSMC_OK) {
            send_command(sock, KIND_STOP, (uint64_t)k, NULL);
            fprintf(stderr, "afsmc_loop: afsmc_step refused the robot's state of cycle %ld (not finite)\n", k);
            goto done;
        }
        stepped = now_ns();
        send_command(sock, KIND_TORQUE, (uint64_t)k, out.tau);
        sent = now_ns();
        wait[k] = received - woke;
        step[k] = stepped - received;
        cycle[k] = sent - woke;
        misses += sent > nanoseconds(&deadline) + period;
        if (fresh && t >= o.settle) {
            double q_d[NV], dq_d[NV], ddq_d[NV];
            afsmc_reference(t, q_d, dq_d, ddq_d);
            for (j = 0; j < NV; ++j) {
                const double e = fabs(q_d[j] - robot.q[j]);
                worst[j] = e > worst[j] ? e : worst[j];
                squares[j] += e * e;
            }
            ++settled;
        }
    }
    send_command(sock, KIND_STOP, (uint64_t)cycles, NULL);

    fprintf(stderr, "afsmc_loop: %ld cycles of %.6g s, %s\n", cycles, AFSMC_CONTROL_DT, scheduler);
    fprintf(stderr, "deadline misses %ld (%.3f %%), late robot states %ld\n", misses, 100.0 * misses / cycles,
            late);
    fprintf(stderr, "%-22s %10s %10s %10s\n", "[us]", "p50", "p99", "max");
    print_times("wake-up latency", wake, cycles, stderr);
    print_times("wait for the state", wait, cycles, stderr);
    print_times("afsmc_step", step, cycles, stderr);
    print_times("cycle (wake to send)", cycle, cycles, stderr);
    printf("{\"cycles\": %ld, \"period_ns\": %lld, \"misses\": %ld, \"late_states\": %ld, \"scheduler\": \"%s\", ",
           cycles, (long long)period, misses, late, scheduler);
    json_times("wake_ns", wake, cycles);
    json_times("wait_ns", wait, cycles);
    json_times("step_ns", step, cycles);
    json_times("cycle_ns", cycle, cycles);
    printf("\"settle\": %.17g, \"settled_states\": %ld, ", o.settle, settled);
    if (settled == 0) { /* no fresh state after --settle: nothing measured */
        printf("\"max_error\": null, \"rms_error\": null}\n");
    } else {
        printf("\"max_error\": [");
        for (j = 0; j < NV; ++j) {
            printf("%s%.17g", j ? ", " : "", worst[j]);
        }
        printf("], \"rms_error\": [");
        for (j = 0; j < NV; ++j) {
            printf("%s%.17g", j ? ", " : "", sqrt(squares[j] / (double)settled));
        }
        printf("]}\n");
    }
    status = 0;
done:
    if (sock >= 0) {
        close(sock);
    }
    free(wake);
    free(wait);
    free(step);
    free(cycle);
    return status;
}
