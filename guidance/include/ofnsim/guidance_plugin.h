/* ofnsim guidance plug-in interface, version 2 (2 added ofn_guidance_host.claim_output).
 *
 * A guidance plug-in turns the vehicle's navigation solution and the latest sensor data into a
 * command trajectory. It is a plain C interface so a plug-in can be built out of tree and loaded
 * from a shared library (`guidance.plugin: path/to/libfoo.so`), or linked in (`builtin:NAME`).
 *
 * A shared library exports one symbol:
 *     const ofn_guidance_api* ofn_guidance_plugin_v1(void);
 * The host checks `abi_version == OFN_GUIDANCE_ABI_VERSION` and refuses anything else.
 *
 * Units are SI; frames as in ofnsim: world frame W right-handed with z up.
 * Call order, once per guidance tick: step(), then any number of sample() calls (the controller
 * samples at its own rate between steps). All calls come from one host thread; a plug-in may
 * run its own threads internally but must give the same results for the same inputs unless
 * the configuration asks for real time (`"realtime": true`).
 */
#ifndef OFNSIM_GUIDANCE_PLUGIN_H
#define OFNSIM_GUIDANCE_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define OFN_GUIDANCE_ABI_VERSION 2u

/* Status codes returned by step(). */
enum ofn_guidance_status {
  OFN_GUIDANCE_OK = 0,      /* command trajectory available */
  OFN_GUIDANCE_ARRIVED = 1, /* mission complete: final waypoint reached */
  OFN_GUIDANCE_ERROR = 2    /* numerical or internal failure; see last_error() */
};

typedef struct ofn_nav_state {
  double t_s;     /* time of validity [s] */
  double p_W[3];  /* position [m] */
  double v_W[3];  /* velocity [m/s] */
  double a_W[3];  /* acceleration [m/s^2] */
  double q_WB[4]; /* attitude quaternion w, x, y, z */
  double w_B[3];  /* body rates [rad/s] */
} ofn_nav_state;

typedef struct ofn_lidar_point {
  double t_s;           /* beam time [s] */
  double origin_W[3];   /* beam origin [m] */
  double point_W[3];    /* hit point [m]; beam end at max range if hit == 0 */
  double range;         /* [m] */
  int32_t hit;          /* 1 if a return */
  int32_t object_class; /* scene class index, -1 if unknown */
} ofn_lidar_point;

typedef struct ofn_guidance_inputs {
  double t_s;                    /* current simulation time [s] */
  ofn_nav_state nav;             /* latest navigation solution */
  const ofn_lidar_point* points; /* returns of scans completed since the last step (may be 0) */
  size_t n_points;
  double climb_limit_hint_mps; /* host-side estimate of the achievable climb rate; <= 0 if none */
} ofn_guidance_inputs;

typedef struct ofn_command_sample {
  double p_W[3];
  double v_W[3];
  double a_W[3];
  double yaw;      /* [rad] */
  double yaw_rate; /* [rad/s] */
  int32_t valid;   /* 0 until a command exists */
} ofn_command_sample;

/* Services the host offers the plug-in. */
typedef struct ofn_guidance_host {
  void* ctx;
  /* Appends one event to the run's events.jsonl. `json_object` is a JSON object text, e.g.
   * {"type":"solve_failed","iterations":40}; the host adds "t_s" and "source". */
  void (*event)(void* ctx, const char* json_object);
  /* Folder where the plug-in may write its own files (e.g. snapshots); exists for the run. */
  const char* output_dir;
  /* Call before a file is placed under output_dir (`rel_path` relative to it, '/'-separated,
   * no "." or ".." part): the host lists the name in the run folder's manifest first, so a run
   * killed after the file is in place leaves it listed and the next run in that folder removes
   * it. Returns 0 if the file may be written, or non-zero (do not write it) if a file by that
   * name exists and ofnsim did not write it, or the name is unsafe. NULL when there is no run
   * folder (output_dir is ""). */
  int (*claim_output)(void* ctx, const char* rel_path);
} ofn_guidance_host;

typedef struct ofn_guidance_api {
  uint32_t abi_version; /* OFN_GUIDANCE_ABI_VERSION */
  const char* name;     /* e.g. "waypoints", "intoptoa" */

  /* Creates an instance. `config_json` is a JSON object with the scenario's `guidance` section
   * (already validated by the host where the host knows the keys), the `mission`, the `run`
   * settings it needs and the scene's class names. On failure returns NULL and writes a message
   * into err (at most err_len bytes, NUL-terminated). */
  void* (*create)(const char* config_json, const ofn_guidance_host* host, char* err,
                  size_t err_len);
  /* One guidance update. Returns an ofn_guidance_status. */
  int (*step)(void* self, const ofn_guidance_inputs* in);
  /* The command at time t_s (t_s >= time of the last step); fills out. Returns 0 on success. */
  int (*sample)(void* self, double t_s, ofn_command_sample* out);
  /* Applies a timed event (key relative to the guidance section); returns 0 if accepted. */
  int (*set_runtime)(void* self, const char* key, double value);
  /* Extra log columns: the count, their names (with units), and their current values. */
  size_t (*log_column_count)(void* self);
  const char* (*log_column_name)(void* self, size_t i);
  void (*log_values)(void* self, double* out);
  /* A JSON object whose members are added to summary.json (e.g. {"solver":{...}}); the string
   * stays valid until the next call on this instance. */
  const char* (*summary_json)(void* self);
  /* The last error message (empty if none). */
  const char* (*last_error)(void* self);
  void (*destroy)(void* self);
} ofn_guidance_api;

/* Entry point a shared-library plug-in exports. */
typedef const ofn_guidance_api* (*ofn_guidance_entry_fn)(void);
#define OFN_GUIDANCE_ENTRY_SYMBOL "ofn_guidance_plugin_v1"

#ifdef __cplusplus
}
#endif

#endif /* OFNSIM_GUIDANCE_PLUGIN_H */
