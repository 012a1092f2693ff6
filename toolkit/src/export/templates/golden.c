/* Replays the simulator's first samples through the C interface and checks every torque
 * and message bit for bit, and the header's struct sizes against the library's. */
#include <stdio.h>
#include <string.h>

#include "../include/elsync_follower.h"
#include "data/golden_data.h"

static double real(uint64_t w) {
    double d;
    memcpy(&d, &w, sizeof d);
    return d;
}

/* The words of a message in the golden data. */
#define WORDS (9 + ELSYNC_EXO_STATES)

/* A message from its words: seq, send_time, sender | layout << 32, x, zhat, q, eta. */
static ElsyncMessage message(const uint64_t *w) {
    ElsyncMessage m;
    m.seq = w[0];
    m.send_time = real(w[1]);
    m.sender = (uint32_t)(w[2] & 0xFFFFFFFFu);
    m.layout = (uint32_t)(w[2] >> 32);
    for (int k = 0; k < 2; k++) {
        m.x[k] = real(w[3 + k]);
        m.zhat[k] = real(w[5 + k]);
        m.q[k] = real(w[7 + k]);
    }
    for (int k = 0; k < ELSYNC_EXO_STATES; k++) m.eta[k] = real(w[9 + k]);
    return m;
}

int main(void) {
    if (sizeof(ElsyncState) != elsync_sizeof(0) || sizeof(ElsyncMessage) != elsync_sizeof(1) ||
        sizeof(ElsyncOutput) != elsync_sizeof(2)) {
        fprintf(stderr, "header and library disagree on a struct size\n");
        return 1;
    }
    ElsyncState state;
    if (elsync_init(&state) != ELSYNC_OK) return 1;
    for (size_t k = 0; k < GOLDEN_SAMPLES; k++) {
        const uint64_t *r = GOLDEN + k * GOLDEN_RECORD_WORDS;
        ElsyncMessage inbox[ELSYNC_IN_DEGREE + 1];
        for (int j = 0; j < ELSYNC_IN_DEGREE; j++) inbox[j] = message(r + 3 + WORDS * j);
        ElsyncMessage leader = message(r + 3 + WORDS * ELSYNC_IN_DEGREE);
        const uint64_t *want = r + 3 + WORDS * (ELSYNC_IN_DEGREE + 1);
        double q[2] = {real(r[1]), real(r[2])};
        ElsyncOutput out;
        int32_t rc = elsync_step(&state, real(r[0]), q, inbox, &leader, &out);
        if (rc != ELSYNC_OK) {
            fprintf(stderr, "sample %zu: elsync_step returned %d\n", k, (int)rc);
            return 1;
        }
        ElsyncMessage expected = message(want + 2);
        uint8_t got_bytes[ELSYNC_MESSAGE_BYTES], want_bytes[ELSYNC_MESSAGE_BYTES];
        elsync_message_encode(&out.message, got_bytes);
        elsync_message_encode(&expected, want_bytes);
        if (memcmp(&out.tau[0], &want[0], 8) || memcmp(&out.tau[1], &want[1], 8) ||
            memcmp(got_bytes, want_bytes, ELSYNC_MESSAGE_BYTES)) {
            fprintf(stderr, "sample %zu: torque or message differs from the simulator's\n", k);
            return 1;
        }
        ElsyncMessage back;
        if (elsync_message_decode(got_bytes, sizeof got_bytes, &back) != ELSYNC_OK ||
            memcmp(&back, &out.message, sizeof back)) {
            fprintf(stderr, "sample %zu: the message does not decode to itself\n", k);
            return 1;
        }
    }
    ElsyncOutput out;
    double q[2] = {0.0, 0.0};
    uint8_t short_bytes[ELSYNC_MESSAGE_BYTES - 1] = {0};
    ElsyncMessage m;
    if (elsync_step(NULL, 1e9, q, NULL, NULL, &out) != ELSYNC_E_NULL_POINTER ||
        elsync_message_decode(short_bytes, sizeof short_bytes, &m) != ELSYNC_E_WRONG_LENGTH) {
        fprintf(stderr, "a null pointer or a short message was not refused\n");
        return 1;
    }
    printf("%d samples bit for bit\n", (int)GOLDEN_SAMPLES);
    return 0;
}
