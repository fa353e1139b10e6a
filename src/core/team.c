#define _GNU_SOURCE
#include "core/team.h"

#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <time.h>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define CPU_RELAX() _mm_pause()
#else
#define CPU_RELAX() ((void)0)
#endif

/* How long a waiting member spins before it sleeps: long enough to bridge
 * the serial work between two force evaluations of a step, short enough
 * that a team left idle (between segments, while a picture is drawn) gives
 * its cores back at once. */
#define SPIN_NS  200000L
#define YIELD_NS 20000L

struct anet_team {
    int n;
    pthread_t *threads;
    int started; /* threads made */
    anet_team_fn fn;
    void *ctx;
    /* sequentially consistent throughout: a member going to sleep and one
     * waking it must see each other's counter (gen or left against sleep) */
    atomic_uint gen;  /* bumped by each run; workers start when it changes */
    atomic_int left;  /* workers still in the current run */
    atomic_int quit;  /* 1: workers leave */
    atomic_int sleep; /* members asleep on cv (workers) or done_cv (the caller) */
    pthread_mutex_t lock;
    pthread_cond_t cv, done_cv;
};

typedef struct {
    anet_team *t;
    int index;
} worker_arg;

static long now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1000000000L + ts.tv_nsec;
}

/* Waits by spinning until ready(t, v) holds or SPIN_NS pass; 1 if it
 * holds. After the first YIELD_NS it yields the processor at each turn, so
 * that on a machine with more threads than free cores the member it waits
 * for gets to run. */
static int spin_until(anet_team *t, int (*ready)(anet_team *, unsigned), unsigned v)
{
    long start = 0, ns = 0;
    for (int i = 0;; i++) {
        if (ready(t, v))
            return 1;
        if ((i & 63) == 63) {
            ns = now_ns();
            if (start == 0)
                start = ns;
            else if (ns - start > SPIN_NS)
                return 0;
        }
        if (start != 0 && ns - start > YIELD_NS)
            sched_yield();
        else
            CPU_RELAX();
    }
}

static int new_run(anet_team *t, unsigned seen)
{
    return atomic_load(&t->gen) != seen || atomic_load(&t->quit);
}

static int all_done(anet_team *t, unsigned unused)
{
    (void)unused;
    return atomic_load(&t->left) == 0;
}

static void *worker(void *p)
{
    worker_arg a = *(worker_arg *)p;
    free(p);
    anet_team *t = a.t;
    unsigned seen = 0; /* gen when the threads were made: the first run bumps it, perhaps
                          before this thread gets here */
    for (;;) {
        if (!spin_until(t, new_run, seen)) {
            pthread_mutex_lock(&t->lock);
            atomic_fetch_add(&t->sleep, 1);
            while (!new_run(t, seen))
                pthread_cond_wait(&t->cv, &t->lock);
            atomic_fetch_sub(&t->sleep, 1);
            pthread_mutex_unlock(&t->lock);
        }
        if (atomic_load(&t->quit))
            return NULL;
        seen = atomic_load(&t->gen);
        t->fn(t->ctx, a.index, t->n);
        if (atomic_fetch_sub(&t->left, 1) == 1 && atomic_load(&t->sleep) > 0) {
            /* the caller may be asleep on done_cv */
            pthread_mutex_lock(&t->lock);
            pthread_cond_broadcast(&t->done_cv);
            pthread_mutex_unlock(&t->lock);
        }
    }
}

/* Wakes sleeping workers after gen or quit changed. */
static void wake_workers(anet_team *t)
{
    if (atomic_load(&t->sleep) > 0) {
        pthread_mutex_lock(&t->lock);
        pthread_cond_broadcast(&t->cv);
        pthread_mutex_unlock(&t->lock);
    }
}

anet_team *anet_team_alloc(int n)
{
    if (n < 1)
        n = 1;
    anet_team *t = calloc(1, sizeof *t);
    if (t == NULL)
        return NULL;
    t->n = n;
    atomic_init(&t->gen, 0);
    atomic_init(&t->left, 0);
    atomic_init(&t->quit, 0);
    atomic_init(&t->sleep, 0);
    pthread_mutex_init(&t->lock, NULL);
    pthread_cond_init(&t->cv, NULL);
    pthread_cond_init(&t->done_cv, NULL);
    if (n > 1 && (t->threads = calloc((size_t)n - 1, sizeof *t->threads)) == NULL) {
        anet_team_free(t);
        return NULL;
    }
    for (int i = 1; i < n; i++) {
        worker_arg *a = malloc(sizeof *a);
        if (a == NULL) {
            anet_team_free(t);
            return NULL;
        }
        *a = (worker_arg){t, i};
        if (pthread_create(&t->threads[i - 1], NULL, worker, a) != 0) {
            free(a);
            anet_team_free(t);
            return NULL;
        }
        t->started++;
    }
    return t;
}

void anet_team_free(anet_team *t)
{
    if (t == NULL)
        return;
    atomic_store(&t->quit, 1);
    pthread_mutex_lock(&t->lock);
    pthread_cond_broadcast(&t->cv);
    pthread_mutex_unlock(&t->lock);
    for (int i = 0; i < t->started; i++)
        pthread_join(t->threads[i], NULL);
    free(t->threads);
    pthread_mutex_destroy(&t->lock);
    pthread_cond_destroy(&t->cv);
    pthread_cond_destroy(&t->done_cv);
    free(t);
}

int anet_team_size(const anet_team *t)
{
    return t != NULL ? t->n : 1;
}

void anet_team_run(anet_team *t, anet_team_fn fn, void *ctx)
{
    if (t == NULL || t->n == 1) {
        fn(ctx, 0, 1);
        return;
    }
    t->fn = fn;
    t->ctx = ctx;
    atomic_store(&t->left, t->n - 1);
    atomic_fetch_add(&t->gen, 1);
    wake_workers(t);
    fn(ctx, 0, t->n);
    if (!spin_until(t, all_done, 0)) {
        pthread_mutex_lock(&t->lock);
        atomic_fetch_add(&t->sleep, 1);
        while (!all_done(t, 0))
            pthread_cond_wait(&t->done_cv, &t->lock);
        atomic_fetch_sub(&t->sleep, 1);
        pthread_mutex_unlock(&t->lock);
    }
}

int anet_cpus_available(void)
{
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) != 0)
        return 1;
    int n = CPU_COUNT(&set);
    return n > 0 ? n : 1;
}
