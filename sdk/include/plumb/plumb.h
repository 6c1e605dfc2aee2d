/*
 * plumb — physical-plausibility validation of motion, in the host's loop.
 *
 * The only header a host needs. C99; compiles with -Wall -Wextra -Werror as
 * C and as C++. The plugin (libplumb.so / plumb.dll) exports exactly one
 * symbol, `plumb_entry`; everything else is reached through it:
 *
 *     const plumb_entry_t* e = <dlsym(lib, "plumb_entry")>;
 *     e->init(PLUMB_VERSION, &host, &msg);              // [main-thread]
 *     const plumb_core_v1* core = e->get_factory(PLUMB_CORE_V1);
 *     core->model_create(&model_info, &model, &msg);    // [thread-safe]
 *     core->validator_create(model, &vinfo, &v, &msg);  // [thread-safe]
 *     core->validator_step(v, &pose, &result);          // [real-time]
 *
 * Threading rules, tagged on every function:
 *   [main-thread]  call from one thread at a time, never concurrently with
 *                  any other plumb call (init/deinit only).
 *   [thread-safe]  may be called from any thread concurrently with other
 *                  calls, as long as no two threads use the same *mutable*
 *                  object (validator) at once. Models are immutable and may
 *                  be shared by any number of threads.
 *   [real-time]    [thread-safe], and additionally: no heap allocation, no
 *                  lock, no system call, no exception, no logging. Cost is
 *                  bounded by the model size.
 *
 * Conventions (SPEC §4): inside, SI units and a right-handed Z-up world with
 * gravity (0, 0, -9.81). The host declares its own units, up axis,
 * handedness and quaternion component order once, in the model's
 * plumb_conventions; poses are given in those conventions. Results are in SI
 * units, in the frame chosen by plumb_validator_create_info.output_frame.
 *
 * ABI rules (after Vulkan and CLAP): every struct that may grow begins with
 * `struct_size` (set it to sizeof(the struct) as your header defines it);
 * fields are only ever appended; enums are fixed-width integers; statuses are
 * signed 32-bit (negative = error). No exception crosses the boundary and
 * the plugin never prints, aborts or exits.
 */
#ifndef PLUMB_PLUMB_H
#define PLUMB_PLUMB_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- export */
#if defined(_WIN32) || defined(__CYGWIN__)
#  define PLUMB_CALL __cdecl
#  ifdef PLUMB_BUILDING_PLUGIN
#    define PLUMB_EXPORT __declspec(dllexport)
#  else
#    define PLUMB_EXPORT __declspec(dllimport)
#  endif
#elif defined(__GNUC__) || defined(__clang__)
#  define PLUMB_CALL
#  define PLUMB_EXPORT __attribute__((visibility("default")))
#else
#  define PLUMB_CALL
#  define PLUMB_EXPORT
#endif

/* --------------------------------------------------------------- version */
/* Header version. Compare with the plugin's runtime version
 * (plumb_entry.plugin_version, plumb_core_v1.get_version): the major number
 * must match; a newer minor only appends. */
#define PLUMB_MAKE_VERSION(major, minor, patch) \
  ((((uint32_t)(major)) << 22) | (((uint32_t)(minor)) << 12) | ((uint32_t)(patch)))
#define PLUMB_VERSION_MAJOR_OF(v) ((uint32_t)(v) >> 22)
#define PLUMB_VERSION_MINOR_OF(v) (((uint32_t)(v) >> 12) & 0x3FFu)
#define PLUMB_VERSION_PATCH_OF(v) ((uint32_t)(v) & 0xFFFu)

#define PLUMB_VERSION_MAJOR 1
#define PLUMB_VERSION_MINOR 1
#define PLUMB_VERSION_PATCH 0
#define PLUMB_VERSION \
  PLUMB_MAKE_VERSION(PLUMB_VERSION_MAJOR, PLUMB_VERSION_MINOR, PLUMB_VERSION_PATCH)

/* ---------------------------------------------------------------- status */
typedef int32_t plumb_status;
enum {
  PLUMB_OK = 0,
  PLUMB_ERROR_INVALID_ARGUMENT = -1,   /* null pointer, bad value, bad size  */
  PLUMB_ERROR_STRUCT_SIZE = -2,        /* struct_size smaller than required */
  PLUMB_ERROR_OUT_OF_MEMORY = -3,      /* an allocation failed               */
  PLUMB_ERROR_INCOMPATIBLE_VERSION = -4, /* host of another major version    */
  PLUMB_ERROR_NOT_INITIALIZED = -5,    /* call init first                    */
  PLUMB_ERROR_ALREADY_INITIALIZED = -6,/* init with a different host        */
  PLUMB_ERROR_INVALID_HANDLE = -7,     /* not a live object of that type     */
  PLUMB_ERROR_MODEL_MISMATCH = -8,     /* validator belongs to another model */
  PLUMB_ERROR_INVALID_SKELETON = -9,   /* skeleton description rejected      */
  PLUMB_ERROR_NOT_HUMANOID = -10,      /* no body model can be built         */
  PLUMB_ERROR_INVALID_POSE = -11,      /* NaN, wrong count, time not after   */
  PLUMB_ERROR_OUT_OF_RANGE = -12,      /* index past the end                 */
  PLUMB_ERROR_OBJECTS_ALIVE = -13,     /* deinit with objects still alive    */
  PLUMB_ERROR_UNSUPPORTED = -14,       /* valid request this build can't do  */
  PLUMB_ERROR_INTERNAL = -15           /* a bug in plumb: please report      */
};

/* A message buffer for calls that have no object to keep an error in
 * (init, create). Optional everywhere: pass NULL to ignore. */
#define PLUMB_MESSAGE_CAPACITY 512
typedef struct plumb_message {
  char text[PLUMB_MESSAGE_CAPACITY]; /* NUL-terminated, UTF-8 */
} plumb_message;

/* ------------------------------------------------------------------ host */
enum {
  PLUMB_LOG_TRACE = 0,
  PLUMB_LOG_DEBUG = 1,
  PLUMB_LOG_INFO = 2,
  PLUMB_LOG_WARN = 3,
  PLUMB_LOG_ERROR = 4,
  PLUMB_LOG_OFF = 6
};

/* Optional services the host offers the plugin. Everything is copied at
 * init; the struct need not outlive the call. */
typedef struct plumb_host {
  uint32_t struct_size;
  uint32_t reserved0;
  void* user; /* passed back to every callback */
  /* Allocator: both or neither. When given, every byte the plugin allocates
   * comes from here (the plugin's C++ runtime included). `alignment` is a
   * power of two. Return NULL on failure: the plugin reports
   * PLUMB_ERROR_OUT_OF_MEMORY. Called from the thread that creates or
   * destroys an object, never from a [real-time] call. */
  void* (PLUMB_CALL *allocate)(void* user, size_t size, size_t alignment);
  void (PLUMB_CALL *deallocate)(void* user, void* pointer);
  /* Log sink. Without it the plugin stays silent. Never called from a
   * [real-time] call. `message` is valid for the duration of the call. */
  void (PLUMB_CALL *log)(void* user, int32_t level, const char* message);
  int32_t log_level; /* least severe level delivered (PLUMB_LOG_*) */
  uint32_t reserved1;
} plumb_host;

/* ----------------------------------------------------------------- entry */
#define PLUMB_ENTRY_SYMBOL "plumb_entry"
#define PLUMB_CORE_V1 "plumb.core/1"

typedef struct plumb_entry_t {
  uint32_t abi_version;    /* PLUMB_VERSION the plugin was built with */
  uint32_t reserved0;
  /* [main-thread] Call once before anything else. host_version is the
   * PLUMB_VERSION of the host's header; a different major is refused with
   * PLUMB_ERROR_INCOMPATIBLE_VERSION. `host` may be NULL. Calls nest: each
   * successful init needs one deinit; a nested init must pass the same
   * allocator (or none) or gets PLUMB_ERROR_ALREADY_INITIALIZED. */
  plumb_status (PLUMB_CALL *init)(uint32_t host_version, const plumb_host* host,
                                  plumb_message* error);
  /* [main-thread] Undo one init. Returns PLUMB_ERROR_OBJECTS_ALIVE (and
   * stays initialised) if models or validators are still alive at the last
   * deinit. */
  plumb_status (PLUMB_CALL *deinit)(void);
  /* [thread-safe] The function table for a factory id such as
   * PLUMB_CORE_V1, or NULL if unknown or not initialised. */
  const void* (PLUMB_CALL *get_factory)(const char* factory_id);
} plumb_entry_t;

/* ------------------------------------------------------------- semantics */
/* Anatomical joints (SPEC §4). A skeleton joint carries at most one role. */
typedef int32_t plumb_joint_role;
enum {
  PLUMB_ROLE_AUTO = -1, /* only in overrides: let plumb decide             */
  PLUMB_ROLE_NONE = 0,  /* part of a segment, not an anatomical joint      */
  PLUMB_ROLE_PELVIS = 1, /* the root of the body: pelvis origin            */
  PLUMB_ROLE_LUMBAR = 2,
  PLUMB_ROLE_THORAX = 3,
  PLUMB_ROLE_NECK = 4,
  PLUMB_ROLE_HEAD = 5,  /* head joint (top of the neck chain)              */
  PLUMB_ROLE_HIP_L = 6,
  PLUMB_ROLE_KNEE_L = 7,
  PLUMB_ROLE_ANKLE_L = 8,
  PLUMB_ROLE_TOES_L = 9,
  PLUMB_ROLE_CLAVICLE_L = 10, /* sternoclavicular / scapula joint          */
  PLUMB_ROLE_SHOULDER_L = 11,
  PLUMB_ROLE_ELBOW_L = 12,
  PLUMB_ROLE_WRIST_L = 13,
  PLUMB_ROLE_HIP_R = 14,
  PLUMB_ROLE_KNEE_R = 15,
  PLUMB_ROLE_ANKLE_R = 16,
  PLUMB_ROLE_TOES_R = 17,
  PLUMB_ROLE_CLAVICLE_R = 18,
  PLUMB_ROLE_SHOULDER_R = 19,
  PLUMB_ROLE_ELBOW_R = 20,
  PLUMB_ROLE_WRIST_R = 21,
  PLUMB_ROLE_COUNT = 22
};

/* de Leva's segments (SPEC §4). */
typedef int32_t plumb_segment_kind;
enum {
  PLUMB_SEGMENT_NONE = 0,
  PLUMB_SEGMENT_HEAD = 1,        /* head and neck                          */
  PLUMB_SEGMENT_UPPER_TRUNK = 2,
  PLUMB_SEGMENT_MIDDLE_TRUNK = 3,
  PLUMB_SEGMENT_LOWER_TRUNK = 4, /* the pelvis region                      */
  PLUMB_SEGMENT_UPPER_ARM = 5,
  PLUMB_SEGMENT_FOREARM = 6,
  PLUMB_SEGMENT_HAND = 7,
  PLUMB_SEGMENT_THIGH = 8,
  PLUMB_SEGMENT_SHANK = 9,
  PLUMB_SEGMENT_FOOT = 10,       /* toes included unless modelled          */
  PLUMB_SEGMENT_TOES = 11,
  PLUMB_SEGMENT_KIND_COUNT = 12
};

typedef int32_t plumb_side;
enum { PLUMB_SIDE_CENTER = 0, PLUMB_SIDE_LEFT = 1, PLUMB_SIDE_RIGHT = 2 };

/* ------------------------------------------------------------- the model */
typedef int32_t plumb_axis;
enum { PLUMB_AXIS_X = 0, PLUMB_AXIS_Y = 1, PLUMB_AXIS_Z = 2 };

typedef int32_t plumb_handedness;
enum { PLUMB_RIGHT_HANDED = 0, PLUMB_LEFT_HANDED = 1 };

typedef int32_t plumb_quat_order;
enum { PLUMB_QUAT_WXYZ = 0, PLUMB_QUAT_XYZW = 1 };

/* How the host's numbers map onto plumb's SI, right-handed Z-up world.
 * Up Z: identity. Up Y: host (x, y, z) -> (x, -z, y). Up X: host
 * (x, y, z) -> (y, z, x). Left-handed input is then mirrored across the
 * XZ plane (internal y negated): Unreal (Z up, left-handed, cm) is
 * {0.01, PLUMB_AXIS_Z, PLUMB_LEFT_HANDED}. Quaternions are interpreted with
 * the usual formula on the host's coordinates and conjugated by the same
 * change of axes. */
typedef struct plumb_conventions {
  double metres_per_unit;      /* > 0: 0.01 for cm, 0.05644 for CMU units */
  plumb_axis up_axis;
  plumb_handedness handedness;
  plumb_quat_order quaternion_order;
  uint32_t reserved0;
} plumb_conventions;

typedef int32_t plumb_sex;
enum { PLUMB_SEX_UNSPECIFIED = 0, PLUMB_SEX_MALE = 1, PLUMB_SEX_FEMALE = 2 };

/* Vaughan et al. (1999) measures of one leg, metres. 0 = not measured. */
typedef struct plumb_leg_measures {
  double thigh_length_m;
  double mid_thigh_circumference_m;
  double calf_length_m;
  double calf_circumference_m;
  double foot_length_m;
  double malleolus_height_m;
  double malleolus_width_m;
  double foot_breadth_m;
} plumb_leg_measures;

typedef struct plumb_anthropometry {
  uint32_t struct_size;
  uint32_t reserved0;
  plumb_leg_measures left;
  plumb_leg_measures right;
} plumb_anthropometry;

typedef struct plumb_subject {
  plumb_sex sex;                /* unspecified: mean of the male and female tables */
  uint32_t reserved0;
  double mass_kg;               /* 0 = estimate from stature (reported) */
  double height_m;              /* 0 = estimate from segment lengths    */
  const plumb_anthropometry* anthropometry; /* optional (Vaughan regressions) */
} plumb_subject;

/* The skeleton as the host animates it. Joints in topological order:
 * parents[0] == -1 (the root) and 0 <= parents[i] < i for i > 0. A joint's
 * world frame is its parent's world frame moved by its offset (in the
 * parent's frame) and then rotated by its local rotation. End sites are
 * fixed points on a joint (BVH "End Site": toe tips, head top, hands). */
typedef struct plumb_skeleton_desc {
  uint32_t joint_count;
  uint32_t end_site_count;
  const char* const* joint_names;   /* [joint_count], unique, non-empty      */
  const int32_t* parents;           /* [joint_count]                          */
  const double* rest_offsets;       /* [joint_count*3] host units and axes    */
  const double* rest_rotations;     /* [joint_count*4] optional bind pose
                                       (NULL = identity): the pose in which the
                                       body model is measured                  */
  const int32_t* end_site_parents;  /* [end_site_count]                       */
  const double* end_site_offsets;   /* [end_site_count*3] host units and axes */
  const char* const* end_site_names;/* [end_site_count] optional              */
} plumb_skeleton_desc;

enum {
  /* Build kinematics only: no semantics, no body model; any tree works
   * (robots, props, tests). Dynamics results stay invalid. */
  PLUMB_MODEL_KINEMATICS_ONLY = 1u << 0
};

typedef struct plumb_model_create_info {
  uint32_t struct_size;
  uint32_t flags;                   /* PLUMB_MODEL_* */
  const char* name;                 /* optional, for messages */
  plumb_skeleton_desc skeleton;
  plumb_conventions conventions;
  plumb_subject subject;
  /* Optional [joint_count] role per joint; PLUMB_ROLE_AUTO leaves the joint
   * to the automatic mapping (what a JSON map file turns into). */
  const plumb_joint_role* role_overrides;
} plumb_model_create_info;

typedef int32_t plumb_source;
enum { PLUMB_SOURCE_GIVEN = 0, PLUMB_SOURCE_ESTIMATED = 1 };

typedef struct plumb_model_info {
  uint32_t struct_size;
  uint32_t flags;               /* as created */
  uint32_t joint_count;
  uint32_t segment_count;       /* 0 for a kinematics-only model */
  uint32_t end_site_count;
  uint32_t diagnostic_count;
  plumb_sex sex;
  plumb_source mass_source;
  plumb_source height_source;
  uint32_t reserved0;
  double mass_kg;
  double height_m;
  double metres_per_unit;
  /* internal = host_to_internal * host (row-major, 3x3, before scaling) */
  double host_to_internal[9];
  /* whole-body CoM in the rest pose, internal frame, m */
  double rest_com_m[3];
} plumb_model_info;

typedef struct plumb_joint_info {
  uint32_t struct_size;
  int32_t parent;
  const char* name;             /* owned by the model */
  plumb_joint_role role;
  plumb_segment_kind segment;   /* segment whose body this joint's frame carries */
  plumb_side side;
  int32_t segment_index;        /* index for model_get_segment, -1 if none */
  double rest_position_m[3];    /* world, internal frame, bind pose */
  double rest_orientation[4];   /* world, internal frame, bind pose; model's quaternion order */
} plumb_joint_info;

typedef struct plumb_segment_info {
  uint32_t struct_size;
  plumb_segment_kind kind;
  plumb_side side;
  int32_t joint;                /* the joint whose frame carries the segment */
  const char* name;             /* canonical, e.g. "thigh" (owned by the model) */
  double length_m;              /* between the segment's de Leva endpoints */
  double mass_kg;
  double com_local_m[3];        /* CoM in the carrying joint's frame (SI, internal axes) */
  double inertia_local_kgm2[9]; /* about the CoM, carrying joint's frame, row-major */
  double principal_inertia_kgm2[3]; /* sagittal (antero-posterior axis), transverse
                                       (medio-lateral axis), longitudinal */
  double rest_com_m[3];         /* world, internal frame, bind pose */
  double proximal_rest_m[3];    /* de Leva endpoints in the bind pose, world */
  double distal_rest_m[3];
} plumb_segment_info;

typedef int32_t plumb_severity;
enum { PLUMB_SEVERITY_INFO = 0, PLUMB_SEVERITY_WARNING = 1, PLUMB_SEVERITY_ERROR = 2 };

/* What model building decided and noticed: unmapped joints, left/right
 * names that contradict the geometry, estimated values. */
typedef struct plumb_diagnostic {
  uint32_t struct_size;
  plumb_severity severity;
  int32_t joint;                /* joint concerned, or -1 */
  uint32_t reserved0;
  const char* message;          /* owned by the model */
} plumb_diagnostic;

/* ----------------------------------------------------------- the ground */
typedef int32_t plumb_ground_kind;
enum { PLUMB_GROUND_PLANE = 0, PLUMB_GROUND_HEIGHT_QUERY = 1 };

/* Height query: world height (host units, host up axis) of the ground
 * under host point (x, y, z); it may write the ground normal (host axes).
 * Called from [real-time] calls: it must be real-time safe itself. */
typedef double (PLUMB_CALL *plumb_height_fn)(void* user, const double point[3],
                                             double normal_out[3]);

typedef struct plumb_ground {
  uint32_t struct_size;
  plumb_ground_kind kind;
  double point[3];              /* plane: a point on it, host units and axes */
  double normal[3];             /* plane: upward normal, host axes (need not be unit) */
  plumb_height_fn height;       /* height query */
  void* height_user;
} plumb_ground;

/* --------------------------------------------------------- the validator */
typedef int32_t plumb_output_frame;
enum {
  PLUMB_OUTPUT_INTERNAL = 0,    /* SI, right-handed, Z up                    */
  PLUMB_OUTPUT_HOST_AXES = 1    /* SI, in the host's declared axes/handedness */
};

typedef struct plumb_validator_create_info {
  uint32_t struct_size;
  uint32_t lag_frames;          /* results describe frame t - lag (0 = causal), <= 16 */
  plumb_output_frame output_frame;
  uint32_t reserved0;
  const plumb_ground* ground;   /* optional; default: plane z = 0 (internal) */
  /* The real-time low-pass for dynamics is designed for this nominal rate
   * (time stamps may still vary): 0 = 60 Hz. */
  double frame_rate_hz;
  double cutoff_hz;             /* kinematics low-pass for dynamics; 0 = 6 Hz */
  /* Treadmill: the belt surface's velocity, host axes, m/s (its horizontal
   * part is used: stance feet move with it). 0 = overground. */
  double belt_velocity_mps[3];
} plumb_validator_create_info;

/* One frame of the character. All arrays are read during the call only. */
typedef struct plumb_pose {
  uint32_t struct_size;
  uint32_t joint_count;         /* must equal the model's */
  double time_s;                /* strictly increasing; variable rate allowed */
  double root_translation[3];   /* world position of joint 0, host units and axes */
  const double* rotations;      /* [joint_count*4] local rotations, host order */
  const double* translations;   /* optional [joint_count*3] local offsets that
                                   replace the rest offsets (rigs that animate
                                   them), host units; entry 0 is ignored */
} plumb_pose;

/* Bits of plumb_frame_result.valid */
enum {
  PLUMB_VALID_POSE = 1u << 0,          /* joint positions and orientations */
  PLUMB_VALID_VELOCITY = 1u << 1,      /* joint linear and angular velocity */
  PLUMB_VALID_COM = 1u << 2,           /* whole-body CoM position */
  PLUMB_VALID_COM_VELOCITY = 1u << 3,
  PLUMB_VALID_COM_ACCELERATION = 1u << 4,
  PLUMB_VALID_CONTACT = 1u << 5,       /* contact states (left_foot/right_foot.in_contact, contacts) */
  PLUMB_VALID_GROUND_REACTION = 1u << 6, /* forces, centres of pressure, free moments */
  PLUMB_VALID_JOINT_LOADS = 1u << 7,   /* joint forces and moments, root residual */
  PLUMB_VALID_MEASURED_FORCES = 1u << 8, /* the reactions are measured (force plates), not estimated */
  PLUMB_VALID_SCORE = 1u << 9          /* score, criteria and repair signals */
};

/* The ground's reaction on one foot. */
typedef struct plumb_foot_reaction {
  uint32_t in_contact;          /* 1 while the foot is on the ground */
  uint32_t reserved0;
  double force_n[3];            /* ground on foot, world (0 off the ground) */
  double cop_m[3];              /* centre of pressure on the ground, world; NaN off the ground */
  double free_moment_nm;        /* about the ground normal through the CoP */
  double cop_outside_m;         /* how far the CoP lies outside the foot's support (0 inside) */
} plumb_foot_reaction;

/* A load-bearing contact other than the feet (knee, hand, elbow, pelvis). */
typedef struct plumb_contact_reaction {
  plumb_joint_role body_point;  /* the joint nearest the contact: knee_l, wrist_r, pelvis... */
  uint32_t reserved0;
  double point_m[3];            /* where it acts, world */
  double force_n[3];            /* ground on body, world */
} plumb_contact_reaction;

/* ------------------------------------------------ plausibility score */
/* Criteria (docs/score.md: the quantity, its threshold and the source). */
typedef int32_t plumb_criterion;
enum {
  PLUMB_CRITERION_UNEXPLAINED_WRENCH = 0, /* demanded wrench no admissible contact explains: force / body
                                             weight, or (stance, sustained; flight) moment about the CoM /
                                             (weight x CoM height); the threshold says which */
  PLUMB_CRITERION_FOOT_SKATING = 1,       /* slide of the most planted foot point, mm over 0.5 s, or
                                             the sustained slide (the window's slowest planted speed
                                             x 0.5 s); the threshold says which */
  PLUMB_CRITERION_GROUND_PENETRATION = 2, /* sole below the ground, mm */
  PLUMB_CRITERION_FLOATING = 3,           /* planted foot above the ground, mm (or either foot
                                             in a flight whose body is held up) */
  PLUMB_CRITERION_JOINT_LOAD = 4,         /* joint moment / published maximum */
  PLUMB_CRITERION_JOINT_RANGE = 5,        /* angle beyond the published range, deg (knee and elbow
                                             hyperextension; the neck, trunk and knee turns: the
                                             threshold is that range's allowance) */
  PLUMB_CRITERION_BONE_LENGTH = 6,        /* segment length change, mm */
  PLUMB_CRITERION_KINEMATIC_NOISE = 7,    /* jitter, teleports, a limb's pop: high-order residual, mm */
  PLUMB_CRITERION_COUNT = 8
};

typedef int32_t plumb_verdict;
enum { PLUMB_VERDICT_PLAUSIBLE = 0, PLUMB_VERDICT_IMPLAUSIBLE = 1, PLUMB_VERDICT_NOT_ASSESSABLE = 2 };

/* One criterion on one frame (or over a clip). */
typedef struct plumb_criterion_score {
  double score;                 /* [0, 1]; NaN when not assessable */
  double value;                 /* the physical quantity, in the criterion's unit */
  double threshold;             /* where the score starts to fall (1 below it, 0 at twice): that
                                   frame's (a flight's, one joint's noise, the frame rate's), over a
                                   clip the one of the frame furthest beyond its threshold */
  plumb_joint_role joint;       /* the joint to blame (PLUMB_ROLE_NONE if none) */
  uint32_t assessable;          /* 0: cannot be judged on this motion (docs/score.md) */
} plumb_criterion_score;

/* Static description of a criterion (core.criterion_info). */
typedef struct plumb_criterion_info {
  uint32_t struct_size;
  plumb_criterion id;
  const char* name;             /* "unexplained_wrench", ... (static) */
  const char* unit;             /* unit of value, e.g. "mm" */
  double threshold;             /* the criterion's reference threshold (a frame's may differ) */
  const char* source;           /* the published source or the calibration (static) */
} plumb_criterion_info;

/* The clip score so far (validator) or of a whole clip (analysis). */
typedef struct plumb_clip_score {
  uint32_t struct_size;
  plumb_verdict verdict;
  double score;                 /* [0, 1]; NaN when nothing is assessable yet */
  uint32_t frame_count;         /* frames scored */
  plumb_criterion worst_criterion; /* of the worst window (-1 if none) */
  double worst_start_s, worst_end_s, worst_score;
  plumb_criterion_score criteria[PLUMB_CRITERION_COUNT]; /* per-criterion clip scores */
} plumb_clip_score;

/* Caller-owned output. Per-joint arrays are optional (NULL = not wanted);
 * when given they hold joint_capacity entries (>= the model's joint count).
 * Later versions append fields; the plugin writes only the fields that fit
 * in struct_size. */
typedef struct plumb_frame_result {
  uint32_t struct_size;
  uint32_t joint_capacity;
  int64_t frame;                /* index of the frame described (t - lag), counting
                                   steps since create/reset from 0; -1 = none yet */
  double time_s;                /* that frame's time stamp */
  uint32_t valid;               /* PLUMB_VALID_* */
  uint32_t reserved0;
  double* joint_position_m;           /* [joint_capacity*3] world */
  double* joint_orientation;          /* [joint_capacity*4] world, model's quaternion order */
  double* joint_velocity_mps;         /* [joint_capacity*3] world linear velocity */
  double* joint_angular_velocity_radps; /* [joint_capacity*3] world angular velocity */
  double com_position_m[3];           /* whole-body centre of mass, world */
  double com_velocity_mps[3];
  double com_acceleration_mps2[3];
  /* ground reaction (PLUMB_VALID_CONTACT, PLUMB_VALID_GROUND_REACTION) */
  plumb_foot_reaction left_foot;
  plumb_foot_reaction right_foot;
  uint32_t contact_capacity;          /* entries available in `contacts` */
  uint32_t contact_count;             /* entries written */
  plumb_contact_reaction* contacts;   /* optional [contact_capacity] */
  /* joint loads (PLUMB_VALID_JOINT_LOADS): what the parent exerts on the
   * child at the joint centre. The root's entry is the residual: the wrench
   * at the pelvis origin that no admissible contact explains (OpenSim's
   * convention). */
  double root_residual_force_n[3];    /* world */
  double root_residual_moment_nm[3];  /* world, about the root joint */
  double* joint_force_n;              /* [joint_capacity*3] world */
  double* joint_moment_nm;            /* [joint_capacity*3] world */
  double* joint_moment_parent_nm;     /* [joint_capacity*3] in the parent joint's frame */
  double* joint_moment_anatomical_nm; /* [joint_capacity*3] flexion, adduction, internal
                                         rotation (docs/dynamics.md; 0 for joints without
                                         an anatomical role) */
  /* plausibility (PLUMB_VALID_SCORE) */
  double score;                       /* frame score in [0, 1]; NaN if nothing assessable */
  double clip_score;                  /* running clip score after this frame */
  plumb_criterion worst_criterion;    /* the criterion behind the frame score (-1 none) */
  uint32_t reserved1;
  plumb_criterion_score criteria[PLUMB_CRITERION_COUNT];
  /* repair signals for adaptation algorithms */
  double cop_outside_support_m;       /* how far the demanded CoP leaves the support */
  double root_correction_force_n[3];  /* add at the root to make the frame admissible */
  double root_correction_moment_nm[3];
  double root_height_offset_m;        /* move the root along up by this to remove
                                         penetration (+) or floating (-) */
} plumb_frame_result;

/* One character's work in a batch. */
typedef struct plumb_step_item {
  struct plumb_validator* validator;
  const plumb_pose* pose;
  plumb_frame_result* result;
  plumb_status status;          /* written by step_many */
  uint32_t reserved0;
} plumb_step_item;

typedef struct plumb_model plumb_model;         /* opaque, immutable */
typedef struct plumb_validator plumb_validator; /* opaque, one per character */
typedef struct plumb_analysis plumb_analysis;   /* opaque, one analysed clip */

/* -------------------------------------------------- whole-clip analysis */
/* A clip in the host's conventions, frame-major. */
typedef struct plumb_clip_desc {
  uint32_t struct_size;
  uint32_t frame_count;
  const double* times_s;            /* [frame_count] strictly increasing */
  const double* root_translations;  /* [frame_count*3] host units and axes */
  const double* rotations;          /* [frame_count*joint_count*4] local, host order */
  const double* translations;       /* optional [frame_count*joint_count*3] */
  const uint8_t* excluded;          /* optional [frame_count]: 1 = leave out (bind pose...) */
  /* Appended: a host passing the struct up to `excluded` (struct_size 48 on
   * 64-bit builds) is accepted and gets flags = 0. */
  uint32_t flags;                   /* PLUMB_CLIP_* */
  uint32_t reserved0;               /* 0 */
  /* With PLUMB_CLIP_LOOP: the cycle's duration. 0 = the included frames'
   * count x their frame step (the frame after the last included frame is
   * the first one); any other value must agree with that within a tenth of
   * a frame (a check that the included frames are exactly one period). */
  double loop_period_s;
} plumb_clip_desc;

/* plumb_clip_desc.flags */
enum {
  /* The clip is one cycle of a looping motion (a game's walk cycle): the
   * included frames (leading and trailing excluded frames left out, e.g. a
   * duplicate of the first pose at the end) are one period. Filters,
   * derivatives and stance phases then wrap around the seam instead of
   * treating the ends as boundaries; a root that travels is unwrapped by
   * its displacement per cycle (docs/inputs.md "Looping clips"). */
  PLUMB_CLIP_LOOP = 1u << 0
};

typedef int32_t plumb_contact_method;
enum {
  PLUMB_CONTACT_AUTO = 0,           /* the best method for the contact points available */
  PLUMB_CONTACT_VELOCITY = 1,       /* paper §6.1: heel strike < 0.73 m/s, toe off > 0.39 m/s */
  PLUMB_CONTACT_AMPLITUDE = 2,      /* below 13 % of the foot's elevation over a cycle */
  PLUMB_CONTACT_CONFIGURATION = 3   /* knee extension maxima, feet crossing */
};

typedef int32_t plumb_treadmill_mode;
enum {
  PLUMB_TREADMILL_AUTO = 0,         /* detect a root that does not advance */
  PLUMB_TREADMILL_OFF = 1,
  PLUMB_TREADMILL_GIVEN = 2         /* belt_velocity below */
};

/* Measured ground reactions (force plates) per foot, SI, host axes, on
 * their own clock (times_s; any rate: resampled onto the clip). */
typedef struct plumb_measured_forces {
  uint32_t struct_size;
  uint32_t sample_count;
  const double* times_s;            /* [sample_count] */
  const double* left_force_n;       /* [sample_count*3] ground on the left foot */
  const double* left_cop_m;         /* [sample_count*3] NaN where unloaded */
  const double* left_free_moment_nm;/* [sample_count] about the vertical */
  const double* right_force_n;
  const double* right_cop_m;
  const double* right_free_moment_nm;
} plumb_measured_forces;

enum {
  /* Use the measured forces instead of estimating them (classical inverse
   * dynamics; the root residual is the dynamic-consistency check). Without
   * it, measured forces are only compared with the estimate. */
  PLUMB_ANALYSIS_USE_MEASURED = 1u << 0,
  /* Run the real-time pipeline frame by frame (as validator_step with
   * lag_frames) instead of the zero-phase offline one. */
  PLUMB_ANALYSIS_REALTIME = 1u << 1
};

typedef struct plumb_analysis_info {
  uint32_t struct_size;
  uint32_t flags;                   /* PLUMB_ANALYSIS_* */
  double cutoff_hz;                 /* kinematics low-pass for dynamics; 0 = 6 Hz (walking) */
  plumb_contact_method contact_method;
  plumb_treadmill_mode treadmill;
  double belt_velocity_mps[3];      /* belt surface velocity, host axes */
  uint32_t lag_frames;              /* with PLUMB_ANALYSIS_REALTIME */
  uint32_t reserved0;
  const plumb_ground* ground;       /* optional; default: estimated from the clip */
  const plumb_measured_forces* measured; /* optional */
} plumb_analysis_info;

typedef int32_t plumb_gait_event_kind;
enum { PLUMB_EVENT_HEEL_STRIKE = 0, PLUMB_EVENT_TOE_OFF = 1 };

typedef struct plumb_gait_event {
  uint32_t struct_size;
  plumb_side foot;                  /* PLUMB_SIDE_LEFT or PLUMB_SIDE_RIGHT */
  plumb_gait_event_kind kind;
  uint32_t reserved0;
  int64_t frame;                    /* clip frame (from 0) */
  double time_s;
} plumb_gait_event;

/* The ground penetration and floating are judged against (the analysis'
 * own estimate is used for stance and skating whichever it is). */
typedef int32_t plumb_score_ground;
enum {
  PLUMB_SCORE_GROUND_DECLARED = 0,  /* plumb_analysis_info.ground */
  PLUMB_SCORE_GROUND_FILE = 1,      /* none given: the clip's own plane (its origin, normal along up) */
  PLUMB_SCORE_GROUND_ESTIMATED = 2  /* none given and the file's plane lies above the hips (a
                                     * root-centred file: not a floor; a clip moved as a whole is then
                                     * not seen), or real time: the ground estimated from the clip */
};

#define PLUMB_TEXT_CAPACITY 1024
typedef struct plumb_analysis_summary {
  uint32_t struct_size;
  uint32_t frame_count;
  uint32_t event_count;
  plumb_contact_method contact_method;     /* the method used */
  char contact_reason[PLUMB_TEXT_CAPACITY];/* why that method */
  char contact_points[PLUMB_TEXT_CAPACITY];/* e.g. "heel+toe" */
  char motion_kind[32];                    /* "overground", "treadmill", "in_place" */
  double belt_velocity_mps[3];             /* host axes (0 unless treadmill) */
  char filter_kind[64];                    /* e.g. "butterworth-2 zero-phase" */
  double cutoff_hz;
  double delay_ms;                         /* output delay of the filter (0 offline) */
  double peak_vertical_n[2];               /* [0] left, [1] right: estimated GRF peaks */
  double ground_height_m;                  /* along the up axis, host axes */
  plumb_clip_score score;                  /* the clip's plausibility */
  /* Appended in 1.1 (filled when struct_size covers them; a host built
   * against 1.0 passes the struct up to `score` and gets that part). */
  plumb_score_ground score_ground;         /* what penetration and floating were judged against */
  uint32_t note_count;                     /* analysis_get_note */
  double score_ground_height_m;            /* that plane's height along the up axis, host axes (m) */
} plumb_analysis_summary;

/* --------------------------------------------------------------- core/1 */
/* The function table returned by get_factory(PLUMB_CORE_V1). New functions
 * are appended; check struct_size before calling one newer than 1.0. */
typedef struct plumb_core_v1 {
  uint32_t struct_size;
  uint32_t reserved0;

  /* [thread-safe] The plugin's runtime version (PLUMB_MAKE_VERSION). */
  uint32_t (PLUMB_CALL *get_version)(void);
  /* [thread-safe] A static English name for a status, e.g. "invalid argument". */
  const char* (PLUMB_CALL *status_name)(plumb_status status);
  /* [thread-safe] Canonical names (SPEC §4): "hip_l", "thigh", "left"...;
   * NULL for an unknown value. role_from_name returns PLUMB_ROLE_AUTO for
   * an unknown name. */
  const char* (PLUMB_CALL *role_name)(plumb_joint_role role);
  plumb_joint_role (PLUMB_CALL *role_from_name)(const char* name);
  const char* (PLUMB_CALL *segment_name)(plumb_segment_kind kind);
  const char* (PLUMB_CALL *side_name)(plumb_side side);

  /* [thread-safe] Build an immutable model. On failure *out_model is NULL
   * and `error` (optional) says what, where (joint) and why. */
  plumb_status (PLUMB_CALL *model_create)(const plumb_model_create_info* info,
                                          plumb_model** out_model,
                                          plumb_message* error);
  /* [thread-safe] Release the host's reference. Validators keep the model
   * alive until they are destroyed. NULL is ignored. */
  void (PLUMB_CALL *model_destroy)(plumb_model* model);
  /* [thread-safe] Queries (all returned strings are owned by the model). */
  plumb_status (PLUMB_CALL *model_get_info)(const plumb_model* model, plumb_model_info* out);
  plumb_status (PLUMB_CALL *model_get_joint)(const plumb_model* model, uint32_t index,
                                             plumb_joint_info* out);
  plumb_status (PLUMB_CALL *model_get_segment)(const plumb_model* model, uint32_t index,
                                               plumb_segment_info* out);
  plumb_status (PLUMB_CALL *model_get_diagnostic)(const plumb_model* model, uint32_t index,
                                                  plumb_diagnostic* out);
  /* [thread-safe] Index of a joint by name, or of the joint with a role. */
  plumb_status (PLUMB_CALL *model_find_joint)(const plumb_model* model, const char* name,
                                              uint32_t* out_index);
  plumb_status (PLUMB_CALL *model_find_role)(const plumb_model* model, plumb_joint_role role,
                                             uint32_t* out_index);

  /* [thread-safe] One validator per character; all its memory is allocated
   * here. It keeps the model alive. */
  plumb_status (PLUMB_CALL *validator_create)(const plumb_model* model,
                                              const plumb_validator_create_info* info,
                                              plumb_validator** out_validator,
                                              plumb_message* error);
  /* [thread-safe] NULL is ignored. */
  void (PLUMB_CALL *validator_destroy)(plumb_validator* validator);
  /* [thread-safe] The last error of this validator ("" if none). Valid until
   * the next call on the validator. */
  const char* (PLUMB_CALL *validator_last_error)(const plumb_validator* validator);
  /* [thread-safe] The model a validator was created from. */
  const plumb_model* (PLUMB_CALL *validator_model)(const plumb_validator* validator);

  /* [real-time] Append a frame and fill `result` (optional) for frame
   * t - lag. A rejected pose (PLUMB_ERROR_INVALID_POSE: not finite, not a
   * unit quaternion, time not after the previous frame's, a root or joint
   * translation beyond 1e7 m of the origin, positions that overflow) leaves
   * the validator as it was for every later call: the next good frame
   * continues the motion as if the rejected one never came. */
  plumb_status (PLUMB_CALL *validator_step)(plumb_validator* validator, const plumb_pose* pose,
                                            plumb_frame_result* result);
  /* [real-time] What step would return for this candidate, without changing
   * the validator in any way. */
  plumb_status (PLUMB_CALL *validator_probe)(plumb_validator* validator,
                                             const plumb_pose* candidate,
                                             plumb_frame_result* result);
  /* [real-time] Forget the motion (as just created); keeps the ground. */
  plumb_status (PLUMB_CALL *validator_reset)(plumb_validator* validator);
  /* [real-time] Change the ground from the next step on. */
  plumb_status (PLUMB_CALL *validator_set_ground)(plumb_validator* validator,
                                                  const plumb_ground* ground);
  /* [real-time] step() for many characters of one model, in order, on the
   * calling thread (the plugin creates no threads: split a crowd across
   * your own workers). Each item gets its status; returns PLUMB_OK when all
   * succeeded, else the first failing status. A validator of another model
   * gets PLUMB_ERROR_MODEL_MISMATCH. */
  plumb_status (PLUMB_CALL *step_many)(const plumb_model* model, plumb_step_item* items,
                                       uint32_t count);

  /* [thread-safe] Analyse a whole clip offline (zero-phase filtering, the
   * best contact method, smooth double-support transitions). The analysis
   * keeps its own copy of the results; the clip's arrays are read during
   * the call only. */
  plumb_status (PLUMB_CALL *analysis_create)(const plumb_model* model,
                                             const plumb_analysis_info* info,
                                             const plumb_clip_desc* clip,
                                             plumb_analysis** out_analysis,
                                             plumb_message* error);
  void (PLUMB_CALL *analysis_destroy)(plumb_analysis* analysis);
  plumb_status (PLUMB_CALL *analysis_get_summary)(const plumb_analysis* analysis,
                                                  plumb_analysis_summary* out);
  /* [thread-safe] The result of one frame, as validator_step fills it
   * (output frame: the host's axes). */
  plumb_status (PLUMB_CALL *analysis_get_frame)(const plumb_analysis* analysis, uint32_t frame,
                                                plumb_frame_result* out);
  plumb_status (PLUMB_CALL *analysis_get_event)(const plumb_analysis* analysis, uint32_t index,
                                                plumb_gait_event* out);

  /* [thread-safe] What a criterion measures, its threshold and source. */
  plumb_status (PLUMB_CALL *criterion_info)(plumb_criterion id, plumb_criterion_info* out);
  /* [real-time] The running clip score of a validator (since create/reset). */
  plumb_status (PLUMB_CALL *validator_get_clip_score)(const plumb_validator* validator,
                                                      plumb_clip_score* out);

  /* Appended in 1.1. [thread-safe] What the analysis noted (index <
   * plumb_analysis_summary.note_count): a criterion it could not assess and
   * why, the ground it judged against, a clip taken as a loop. English,
   * owned by the analysis; PLUMB_ERROR_OUT_OF_RANGE past the last. */
  plumb_status (PLUMB_CALL *analysis_get_note)(const plumb_analysis* analysis, uint32_t index,
                                               const char** out);
} plumb_core_v1;

/* The one exported symbol. */
#if defined(PLUMB_BUILDING_PLUGIN)
PLUMB_EXPORT extern const plumb_entry_t plumb_entry;
#endif

#ifdef __cplusplus
}
#endif

#endif /* PLUMB_PLUMB_H */
