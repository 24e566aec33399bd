/* An example out-of-tree ofnsim guidance plug-in (C99, no dependency but the interface header).
 *
 * Hover-then-go-to-goal: the vehicle holds the position it has at the first guidance step for
 * `hover_time_s`, then flies a straight line to the goal with a trapezoidal speed profile
 * (`speed_mps`, `accel_mps2`) and holds the goal. The goal is the `goal` key, or else the
 * mission's final waypoint. step() returns OFN_GUIDANCE_ARRIVED once the vehicle is within the
 * mission's arrival tolerance of the goal and slower than its arrival speed.
 *
 * Scenario section (numbers in SI units; a shared-library plug-in validates its own keys, and
 * the host passes unit text such as "2 s" as a string, which this plug-in refuses):
 *   guidance: {plugin: /abs/path/libofn_hover_goto.so, hover_time_s: 2, speed_mps: 3,
 *              accel_mps2: 1, goal: [30, 0, 10]}
 *
 * It shows every entry of the interface: configuration from JSON, events, log columns, a
 * summary section and errors. See docs/plugins.md.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ofnsim/guidance_plugin.h"

#define EXPORT __attribute__((visibility("default")))

/* ---- A minimal JSON reader: enough to look up members, elements and numbers. ---- */

static const char* skip_ws(const char* p) {
  while (p && (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')) ++p;
  return p;
}

/* Returns the end of the JSON value starting at p (after whitespace), or NULL if malformed. */
static const char* skip_value(const char* p) {
  p = skip_ws(p);
  if (!p || !*p) return NULL;
  if (*p == '"') {
    for (++p; *p && *p != '"'; ++p)
      if (*p == '\\' && p[1]) ++p;
    return *p == '"' ? p + 1 : NULL;
  }
  if (*p == '{' || *p == '[') {
    const char close = *p == '{' ? '}' : ']';
    p = skip_ws(p + 1);
    if (*p == close) return p + 1;
    for (;;) {
      if (close == '}') {
        p = skip_value(p); /* key */
        p = skip_ws(p);
        if (!p || *p != ':') return NULL;
        ++p;
      }
      p = skip_ws(skip_value(p));
      if (!p) return NULL;
      if (*p == close) return p + 1;
      if (*p != ',') return NULL;
      ++p;
    }
  }
  while (*p && !strchr(",]} \t\r\n", *p)) ++p; /* number, true, false, null */
  return p;
}

/* The value of member `key` of the object at p, or NULL. */
static const char* member(const char* p, const char* key) {
  p = skip_ws(p);
  if (!p || *p != '{') return NULL;
  p = skip_ws(p + 1);
  const size_t n = strlen(key);
  while (p && *p == '"') {
    const char* k = p + 1;
    const char* end = skip_value(p);
    if (!end) return NULL;
    const int match = (size_t)(end - 1 - k) == n && strncmp(k, key, n) == 0;
    p = skip_ws(end);
    if (*p != ':') return NULL;
    p = skip_ws(p + 1);
    if (match) return p;
    p = skip_ws(skip_value(p));
    if (!p || *p != ',') return NULL;
    p = skip_ws(p + 1);
  }
  return NULL;
}

/* Element i of the array at p, or NULL. */
static const char* element(const char* p, int i) {
  p = skip_ws(p);
  if (!p || *p != '[') return NULL;
  p = skip_ws(p + 1);
  if (*p == ']') return NULL;
  for (int k = 0; p; ++k) {
    if (k == i) return p;
    p = skip_ws(skip_value(p));
    if (!p || *p != ',') return NULL;
    p = skip_ws(p + 1);
  }
  return NULL;
}

static int number(const char* p, double* out) {
  p = skip_ws(p);
  if (!p || !*p || *p == '"') return 0;
  char* end = NULL;
  const double v = strtod(p, &end);
  if (end == p || !isfinite(v)) return 0;
  *out = v;
  return 1;
}

static int vec3(const char* p, double out[3]) {
  for (int i = 0; i < 3; ++i)
    if (!number(element(p, i), &out[i])) return 0;
  return element(p, 3) == NULL;
}

/* ---- The plug-in. ---- */

typedef struct instance {
  const ofn_guidance_host* host;
  double hover_time, speed, accel, tolerance, arrival_speed, yaw;
  double goal[3];
  int started; /* first step seen */
  double t0;   /* time of the first step [s] */
  double p0[3];
  double dir[3];          /* unit vector start -> goal */
  double dist;            /* start -> goal [m] */
  double t_acc, t_cruise; /* trapezoid: accelerate, cruise (and decelerate for t_acc) [s] */
  double v_peak;
  int phase; /* 0 hover, 1 go, 2 at the goal */
  int arrived;
  double last_dist;
  char error[256];
  char summary[512];
} instance;

static void set_error(char* err, size_t len, const char* msg) {
  if (err && len) snprintf(err, len, "%s", msg);
}

static void send_event(instance* I, const char* json) {
  if (I->host && I->host->event) I->host->event(I->host->ctx, json);
}

static int read_positive(const char* g, const char* key, double* v, char* err, size_t len) {
  const char* p = member(g, key);
  if (!p) return 1; /* keep the default */
  char msg[160];
  if (!number(p, v) || !(*v > 0.0)) {
    snprintf(msg, sizeof msg, "guidance.%s: expected a positive number in SI units", key);
    set_error(err, len, msg);
    return 0;
  }
  return 1;
}

static void* create(const char* config_json, const ofn_guidance_host* host, char* err,
                    size_t err_len) {
  const char* g = member(config_json, "guidance");
  const char* m = member(config_json, "mission");
  if (!g || !m) {
    set_error(err, err_len, "configuration without guidance or mission");
    return NULL;
  }
  /* Refuse unknown keys, as the host does for its own sections. */
  static const char* known[] = {"hover_time_s", "speed_mps", "accel_mps2", "goal"};
  for (const char* p = skip_ws(g) + 1; (p = skip_ws(p)) && *p == '"';) {
    const char* end = skip_value(p);
    int ok = 0;
    for (size_t i = 0; i < sizeof known / sizeof known[0]; ++i)
      ok |= (size_t)(end - p - 2) == strlen(known[i]) && strncmp(p + 1, known[i], end - p - 2) == 0;
    if (!ok) {
      char msg[200];
      snprintf(msg, sizeof msg,
               "guidance.%.*s: unknown key; known keys: hover_time_s, speed_mps, accel_mps2, goal",
               (int)(end - p - 2), p + 1);
      set_error(err, err_len, msg);
      return NULL;
    }
    p = skip_ws(skip_value(skip_ws(end) + 1));
    if (p && *p == ',') ++p;
  }

  instance* I = calloc(1, sizeof *I);
  if (!I) {
    set_error(err, err_len, "out of memory");
    return NULL;
  }
  I->host = host;
  I->hover_time = 2.0;
  I->speed = 3.0;
  I->accel = 1.0;
  I->tolerance = 1.0;
  I->arrival_speed = 0.5;
  if (!read_positive(g, "hover_time_s", &I->hover_time, err, err_len) ||
      !read_positive(g, "speed_mps", &I->speed, err, err_len) ||
      !read_positive(g, "accel_mps2", &I->accel, err, err_len)) {
    free(I);
    return NULL;
  }
  number(member(m, "arrival_tolerance"), &I->tolerance);
  number(member(m, "arrival_speed"), &I->arrival_speed);
  number(member(m, "start_yaw"), &I->yaw);
  const char* goal = member(g, "goal");
  if (goal) {
    if (!vec3(goal, I->goal)) {
      set_error(err, err_len, "guidance.goal: expected [x, y, z] in metres");
      free(I);
      return NULL;
    }
  } else {
    const char* w = member(m, "waypoints");
    int n = 0;
    while (element(w, n)) ++n;
    if (n == 0 || !vec3(element(w, n - 1), I->goal)) {
      set_error(err, err_len, "no goal: set guidance.goal or give the mission a waypoint");
      free(I);
      return NULL;
    }
  }
  return I;
}

/* Distance along the line and speed at time tau after leaving the hover. */
static void profile(const instance* I, double tau, double* s, double* v, double* a) {
  const double ta = I->t_acc, tc = I->t_cruise, vp = I->v_peak, A = I->accel;
  if (tau <= 0.0) {
    *s = *v = *a = 0.0;
  } else if (tau < ta) {
    *s = 0.5 * A * tau * tau;
    *v = A * tau;
    *a = A;
  } else if (tau < ta + tc) {
    *s = 0.5 * A * ta * ta + vp * (tau - ta);
    *v = vp;
    *a = 0.0;
  } else if (tau < 2.0 * ta + tc) {
    const double r = 2.0 * ta + tc - tau; /* time left */
    *s = I->dist - 0.5 * A * r * r;
    *v = A * r;
    *a = -A;
  } else {
    *s = I->dist;
    *v = *a = 0.0;
  }
}

static int step(void* self, const ofn_guidance_inputs* in) {
  instance* I = self;
  const ofn_nav_state* n = &in->nav;
  for (int i = 0; i < 3; ++i) {
    if (!isfinite(n->p_W[i]) || !isfinite(n->v_W[i])) {
      snprintf(I->error, sizeof I->error, "non-finite navigation input at t = %g s", in->t_s);
      return OFN_GUIDANCE_ERROR;
    }
  }
  if (!I->started) {
    I->started = 1;
    I->t0 = in->t_s;
    double d2 = 0.0;
    for (int i = 0; i < 3; ++i) {
      I->p0[i] = n->p_W[i];
      I->dir[i] = I->goal[i] - I->p0[i];
      d2 += I->dir[i] * I->dir[i];
    }
    I->dist = sqrt(d2);
    for (int i = 0; i < 3; ++i) I->dir[i] = I->dist > 0.0 ? I->dir[i] / I->dist : 0.0;
    if (I->dist > 1e-6 && (fabs(I->dir[0]) + fabs(I->dir[1])) > 1e-9)
      I->yaw = atan2(I->dir[1], I->dir[0]);
    /* Trapezoid, or a triangle when the distance is too short to reach the speed. */
    if (I->dist >= I->speed * I->speed / I->accel) {
      I->v_peak = I->speed;
      I->t_acc = I->speed / I->accel;
      I->t_cruise = (I->dist - I->speed * I->speed / I->accel) / I->speed;
    } else {
      I->v_peak = sqrt(I->dist * I->accel);
      I->t_acc = I->v_peak / I->accel;
      I->t_cruise = 0.0;
    }
    char ev[160];
    snprintf(ev, sizeof ev,
             "{\"type\":\"example_hover\",\"duration_s\":%.17g,\"distance_m\":%.17g}",
             I->hover_time, I->dist);
    send_event(I, ev);
  }
  const double tau = in->t_s - I->t0 - I->hover_time;
  if (I->phase == 0 && tau >= 0.0) {
    I->phase = 1;
    send_event(I, "{\"type\":\"example_go\"}");
  }
  if (I->phase == 1 && tau >= 2.0 * I->t_acc + I->t_cruise) {
    I->phase = 2;
    send_event(I, "{\"type\":\"example_at_goal\"}");
  }
  double d2 = 0.0, v2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    d2 += (n->p_W[i] - I->goal[i]) * (n->p_W[i] - I->goal[i]);
    v2 += n->v_W[i] * n->v_W[i];
  }
  I->last_dist = sqrt(d2);
  if (I->phase == 2 && I->last_dist <= I->tolerance && sqrt(v2) <= I->arrival_speed) I->arrived = 1;
  return I->arrived ? OFN_GUIDANCE_ARRIVED : OFN_GUIDANCE_OK;
}

static int sample(void* self, double t_s, ofn_command_sample* out) {
  const instance* I = self;
  memset(out, 0, sizeof *out);
  if (!I->started) return 1;
  double s, v, a;
  profile(I, t_s - I->t0 - I->hover_time, &s, &v, &a);
  for (int i = 0; i < 3; ++i) {
    out->p_W[i] = I->p0[i] + s * I->dir[i];
    out->v_W[i] = v * I->dir[i];
    out->a_W[i] = a * I->dir[i];
  }
  out->yaw = I->yaw;
  out->yaw_rate = 0.0;
  out->valid = 1;
  return 0;
}

static int set_runtime(void* self, const char* key, double value) {
  instance* I = self;
  if (strcmp(key, "speed_mps") == 0 && value > 0.0 && !I->started) {
    I->speed = value;
    return 0;
  }
  return 1; /* not a run-time key (the speed only before the first step) */
}

static size_t log_column_count(void* self) {
  (void)self;
  return 2;
}

static const char* log_column_name(void* self, size_t i) {
  (void)self;
  return i == 0 ? "example_phase" : "example_distance_to_goal_m";
}

static void log_values(void* self, double* out) {
  const instance* I = self;
  out[0] = I->phase;
  out[1] = I->last_dist;
}

static const char* summary_json(void* self) {
  instance* I = self;
  snprintf(I->summary, sizeof I->summary,
           "{\"example_plugin\":{\"goal_m\":[%.17g,%.17g,%.17g],\"hover_time_s\":%.17g,"
           "\"distance_m\":%.17g,\"motion_time_s\":%.17g,\"arrived\":%s}}",
           I->goal[0], I->goal[1], I->goal[2], I->hover_time, I->dist, 2.0 * I->t_acc + I->t_cruise,
           I->arrived ? "true" : "false");
  return I->summary;
}

static const char* last_error(void* self) {
  return ((instance*)self)->error;
}

static void destroy(void* self) {
  free(self);
}

static const ofn_guidance_api kApi = {OFN_GUIDANCE_ABI_VERSION,
                                      "example_hover_goto",
                                      create,
                                      step,
                                      sample,
                                      set_runtime,
                                      log_column_count,
                                      log_column_name,
                                      log_values,
                                      summary_json,
                                      last_error,
                                      destroy};

EXPORT const ofn_guidance_api* ofn_guidance_plugin_v1(void) {
  return &kApi;
}
