/* MP4 movies through FFmpeg's libavcodec and libavformat, in-process.
 *
 * H.264 (libx264), yuv420p, constant rate factor and preset settable, frame
 * rate settable, "faststart" (the index moved to the front, so a browser
 * streams the file), frame i stamped at i/fps. Frames arrive as 8-bit RGBA,
 * top row first, and are converted with libswscale. Odd sizes are rounded
 * down to even (yuv420p needs even sizes): anet_movie_size says which size
 * the file gets. The file is written under a temporary name and renamed on
 * anet_movie_close, after the encoder is flushed and the trailer written; a
 * failure removes the temporary.
 *
 * The encoding runs on a thread of the movie's own: anet_movie_frame copies
 * the frame into a queue of ANET_MOVIE_SLOTS frame buffers and returns at
 * once unless all are full (then it waits for the oldest to be encoded), so
 * the caller renders the next frame while the last ones are encoded. The
 * queue holds ANET_MOVIE_SLOTS * width * height * 4 bytes (14.7 MB at
 * 1280 x 720), allocated at open. A failure of the encoding thread is
 * reported by the next anet_movie_frame, or by anet_movie_close. The file is
 * the same, byte for byte, as a sequential encoder's of the same frames
 * and settings.
 */
#ifndef ANET_MOVIE_H
#define ANET_MOVIE_H

#include "core/error.h"

/* Frames anet_movie_frame can queue ahead of the encoder. */
#define ANET_MOVIE_SLOTS 4

/* The default x264 settings, anet's (outputs.movie.crf and .preset, whose
 * defaults in src/scene/schema.c are the same; tests/test_scene.c checks
 * it): the cheapest measured to keep the project's frames at a luma PSNR
 * of 45 dB or more against the lossless movie (docs/movies.md "Presets
 * and crf"). */
#define ANET_MOVIE_DEFAULT_CRF    9
#define ANET_MOVIE_DEFAULT_PRESET "veryfast"

typedef struct {
    int width, height;  /* of the frames given, 2..16384 */
    int fps;            /* frames per second, 1..240 */
    int crf;            /* x264 constant rate factor 0..51; < 0: ANET_MOVIE_DEFAULT_CRF */
    const char *preset; /* x264 preset, as libx264 knows them; NULL: ANET_MOVIE_DEFAULT_PRESET */
    int threads;        /* encoder threads 0..128; 0: x264's choice (all cores) */
} anet_movie_desc;

typedef struct anet_movie anet_movie;

/* Opens path for writing (under a temporary name). NULL with err set
 * (ANET_EINPUT for bad settings or an unknown preset, ANET_EIO if the file
 * cannot be created or the H.264 encoder is missing, ANET_ENOMEM). */
anet_movie *anet_movie_open(const char *path, const anet_movie_desc *desc, anet_error *err);

/* The size the movie is encoded at (desc's, rounded down to even). */
void anet_movie_size(const anet_movie *m, int *width, int *height);

/* Queues one frame for encoding: width*height*4 bytes of RGBA, top row
 * first (the frame is cropped to the even size), copied before the call
 * returns, so rgba may be reused at once. Waits while ANET_MOVIE_SLOTS
 * frames are queued. ANET_OK, or ANET_EIO when the encoding of an earlier
 * frame failed (err says which frame and why); after a failure the movie
 * is lost: every later call and anet_movie_close fail too. */
int anet_movie_frame(anet_movie *m, const unsigned char *rgba, anet_error *err);

/* Waits until the queued frames are encoded, flushes the encoder, writes
 * the trailer, closes and renames the file into place. Returns ANET_OK or
 * ANET_EIO (a frame failed, or the flush, trailer or rename; the temporary
 * is removed then). Frees m. A movie of no frames is a valid, empty file. */
int anet_movie_close(anet_movie *m, anet_error *err);

/* Discards the movie: stops the encoding thread (after the frame it is
 * encoding; the queued ones are dropped), closes and removes the temporary.
 * Frees m; NULL is a no-op. */
void anet_movie_abort(anet_movie *m);

/* Joins the movies parts[0..n-1] (of the same settings, as anet_movie_open
 * made them) into one at path, without re-encoding: the packets copied,
 * each part's stamped on from where the one before ended, so the file
 * holds every frame of every part once, in order (a part begins with a key
 * frame). Written under a temporary name and renamed. ANET_OK; ANET_EINPUT
 * when a part is not a movie or has other settings; ANET_EIO. n = 0 writes
 * nothing. */
int anet_movie_join(const char *path, const char *const *parts, int n, anet_error *err);

#endif
