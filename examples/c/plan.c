/* Plans a field with the agri C API, exports its mission and checks it.
 *
 *   plan FIELD.geojson OPTIONS_JSON OUT_PLAN.geojson [CANCEL_AFTER_MS]
 *
 * Reads FIELD.geojson, plans it with the options (a JSON object of agriplan.plan's keywords,
 * e.g. '{"width": 5}'), writes the plan GeoJSON to OUT_PLAN.geojson, exports it as
 * QGroundControl missions (written to OUT_PLAN.geojson.N.plan) and prints the checker's coverage.
 * With CANCEL_AFTER_MS a second thread sets the cancel flag after that many milliseconds. The
 * exit code is the API's (0 ok, 2 bad input, 3 cannot be planned or cancelled, 70 internal),
 * and an error's one-line message goes to stderr as "error: ...".
 *
 * Build: cc -std=c11 -I crates/agri-capi/include examples/c/plan.c -L target/debug -lagri_capi -lpthread */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "agri.h"

/* The whole of a file as a NUL-terminated string (NULL when it cannot be read). */
static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 1 << 16, len = 0;
    char *buf = malloc(cap);
    size_t n;
    while (buf && (n = fread(buf + len, 1, cap - len - 1, f)) > 0) {
        len += n;
        if (cap - len - 1 == 0) {
            char *bigger = realloc(buf, cap * 2);
            if (!bigger) { free(buf); buf = NULL; break; }
            buf = bigger;
            cap *= 2;
        }
    }
    fclose(f);
    if (buf) buf[len] = '\0';
    return buf;
}

static int write_file(const char *path, const char *text) {
    FILE *f = fopen(path, "wb");
    if (!f) return -1;
    size_t n = strlen(text);
    int ok = fwrite(text, 1, n, f) == n;
    return (fclose(f) == 0 && ok) ? 0 : -1;
}

struct canceller {
    agri_cancel_t flag;
    long after_ms;
};

static void *cancel_later(void *arg) {
    struct canceller *c = arg;
    struct timespec ts = {c->after_ms / 1000, (c->after_ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
    c->flag = 1;
    return NULL;
}

struct progress {
    int calls;
    char last_stage[64];
};

static void on_progress(const char *stage, double fraction, void *user_data) {
    struct progress *p = user_data;
    p->calls++;
    snprintf(p->last_stage, sizeof p->last_stage, "%s", stage);
    if (fraction < 0.0 || fraction > 1.0) fprintf(stderr, "progress: fraction %g out of range\n", fraction);
}

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr, "usage: %s FIELD.geojson OPTIONS_JSON OUT_PLAN.geojson [CANCEL_AFTER_MS]\n", argv[0]);
        return 2;
    }
    char *field = read_file(argv[1]);
    if (!field) {
        fprintf(stderr, "error: cannot read %s\n", argv[1]);
        return 2;
    }
    fprintf(stderr, "agri %s\n", agri_version());

    struct canceller c = {0, -1};
    pthread_t thread;
    int threaded = argc > 4;
    if (threaded) {
        c.after_ms = atol(argv[4]);
        if (pthread_create(&thread, NULL, cancel_later, &c) != 0) {
            free(field);
            return 70;
        }
    }
    struct progress prog = {0, ""};
    char *plan = NULL, *error = NULL;
    int code = agri_plan_ex(field, argv[2], &c.flag, on_progress, &prog, &plan, &error);
    if (threaded) pthread_join(thread, NULL);
    fprintf(stderr, "progress: %d calls, last stage %s\n", prog.calls, prog.last_stage);
    if (code != AGRI_OK) {
        fprintf(stderr, "error: %s\n", error ? error : "(no message)");
        agri_free(error);
        free(field);
        return code;
    }
    if (write_file(argv[3], plan) != 0) {
        fprintf(stderr, "error: cannot write %s\n", argv[3]);
        code = 2;
        goto out;
    }

    char **files = NULL;
    size_t n_files = 0;
    code = agri_export(plan, "qgc", "{\"altitude\": 3.0}", &files, &n_files, &error);
    if (code != AGRI_OK) {
        fprintf(stderr, "error: %s\n", error);
        agri_free(error);
        goto out;
    }
    for (size_t i = 0; i < n_files; i++) {
        char name[4096];
        snprintf(name, sizeof name, "%s.%zu.plan", argv[3], i);
        if (write_file(name, files[i]) != 0) fprintf(stderr, "error: cannot write %s\n", name);
    }
    printf("missions: %zu\n", n_files);
    agri_free_files(files, n_files);

    char *report = NULL;
    code = agri_check(field, plan, &report, &error);
    if (code == AGRI_OK || code == AGRI_CHECK_FAILED) {
        const char *cov = strstr(report, "\"coverage_pct\":");
        printf("coverage_pct: %.3f\n", cov ? atof(cov + strlen("\"coverage_pct\":")) : -1.0);
        agri_free(report);
    } else {
        fprintf(stderr, "error: %s\n", error);
        agri_free(error);
    }
out:
    agri_free(plan);
    free(field);
    return code;
}
