/* Follower `@ID@`'s controller, exported by `elsync export`: the C interface of
 * src/ffi.rs (checked against it by tests/golden.c, which `cargo test` compiles and runs).
 * Every struct is caller-allocated; nothing is allocated. See README.md. */
#ifndef ELSYNC_FOLLOWER_H
#define ELSYNC_FOLLOWER_H

#include <stddef.h>
#include <stdint.h>

/* This follower's index (the sender of its messages), its in-degree and in-neighbours. */
#define ELSYNC_ID @INDEX@u
#define ELSYNC_IN_DEGREE @IN_DEGREE@
#define ELSYNC_NEIGHBOURS { @NEIGHBOURS@ }
/* The sampling period (s): call elsync_step every ELSYNC_PERIOD seconds. */
#define ELSYNC_PERIOD @PERIOD@
/* The sender of the leader's messages; the encoded size of a message; its layout number. */
#define ELSYNC_LEADER 0xFFFFFFFFu
#define ELSYNC_MESSAGE_BYTES 200
#define ELSYNC_MESSAGE_LAYOUT 2u
/* The leader-observer states a message and the state carry (the heterogeneous design). */
#define ELSYNC_EXO_STATES 16

/* Output.flags */
#define ELSYNC_FLAG_FIRST_SAMPLE 1u
#define ELSYNC_FLAG_STALE_NEIGHBOUR 2u
#define ELSYNC_FLAG_STALE_LEADER 4u

/* Return codes */
#define ELSYNC_OK 0
#define ELSYNC_E_NONFINITE_MEASUREMENT (-1)
#define ELSYNC_E_TIME_NOT_INCREASING (-2)
#define ELSYNC_E_NONFINITE_MESSAGE (-3)
#define ELSYNC_E_WRONG_SENDER (-4)
#define ELSYNC_E_NONFINITE_OUTPUT (-5)
#define ELSYNC_E_NULL_POINTER (-6)
#define ELSYNC_E_WRONG_LENGTH (-7)
#define ELSYNC_E_WRONG_LAYOUT (-8)

/* One message; encoded little-endian in this order (200 bytes). */
typedef struct {
    uint64_t seq;       /* the sender's sample number k */
    double send_time;   /* t_k at the sender (s) */
    uint32_t sender;    /* the sender's index, ELSYNC_LEADER for the leader */
    uint32_t layout;    /* ELSYNC_MESSAGE_LAYOUT */
    double x[2];        /* x' = x - w (x0 from the leader) */
    double zhat[2];     /* z' = zhat - wdot (z0 from the leader) */
    double q[2];        /* measured joint angles (rad; q0 from the leader) */
    double eta[ELSYNC_EXO_STATES]; /* the leader observer's estimate (eta0(t) from the leader);
                                    * zero outside the heterogeneous design */
} ElsyncMessage;

typedef struct {
    double xhat[2];
    double zhat[2];
} ElsyncObserver;

/* The controller's state between samples (opaque to the caller: initialise with elsync_init). */
typedef struct {
    ElsyncObserver observer;
    double correction[2];
    double sigma[2];
    double eta[ELSYNC_EXO_STATES];
    double disturbance[2];
    double leader_path;
    double path;
    double last_q[2];
    double last_time;
    uint64_t samples;
} ElsyncState;

typedef struct {
    double tau[2];          /* joint torques (N m) to hold until the next sample */
    ElsyncMessage message;  /* to send to the out-neighbours */
    uint32_t flags;         /* ELSYNC_FLAG_* or-ed */
} ElsyncOutput;

int32_t elsync_init(ElsyncState *state);
/* q: 2 angles (rad); inbox: ELSYNC_IN_DEGREE messages in the order of ELSYNC_NEIGHBOURS
 * (NULL allowed when it is 0); leader: the leader's latest message. */
int32_t elsync_step(ElsyncState *state, double t_k, const double *q, const ElsyncMessage *inbox,
                    const ElsyncMessage *leader, ElsyncOutput *out);
int32_t elsync_message_encode(const ElsyncMessage *message, uint8_t *bytes);
int32_t elsync_message_decode(const uint8_t *bytes, size_t len, ElsyncMessage *message);
/* sizeof of ElsyncState (0), ElsyncMessage (1), ElsyncOutput (2) as the library sees them. */
size_t elsync_sizeof(uint32_t which);

#endif
