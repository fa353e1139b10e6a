/* The scene text into a libconfig tree (sc_parse_text), with the syntax
 * errors as "FILE:LINE: message".
 *
 * libconfig 1.5 quirks handled here:
 *  - it stores a decimal or hex integer without an L suffix in an int,
 *    silently wrapping anything outside 32 bits (5000000000 reads as
 *    705032704), and saturates 64-bit literals. The text is therefore
 *    pre-scanned: a literal that needs more than 32 bits gets an L suffix,
 *    one that does not fit in 64 bits is turned into a float, which the
 *    integer keys then reject as out of range.
 *  - @include is refused: a scene file is self-contained, and the resolved
 *    scene reproduces a run by itself.
 */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libconfig.h>

#include "scene/schema.h"

static int is_name_start(int ch)
{
    return isalpha(ch) || ch == '*';
}

static int is_name_char(int ch)
{
    return isalnum(ch) || ch == '*' || ch == '-' || ch == '_';
}

/* Whether a number literal starts at text[i]: a digit, or a sign or '.'
 * before one. */
static int starts_number(const char *text, size_t len, size_t i)
{
    unsigned char ch = (unsigned char)text[i];
    return isdigit(ch) ||
           ((ch == '-' || ch == '+' || ch == '.') && i + 1 < len &&
            (isdigit((unsigned char)text[i + 1]) ||
             (text[i + 1] == '.' && i + 2 < len && isdigit((unsigned char)text[i + 2]))));
}

/* A number literal of the text: where it ends, where its digits end (an L
 * or LL suffix may follow them), and what it is. */
typedef struct {
    size_t end, digits_end;
    int hex, is_float, suffix;
} literal;

/* The number literal that starts at text[start] (starts_number). */
static literal scan_number(const char *text, size_t len, size_t start)
{
    literal n = {0};
    size_t j = start;
    if (text[j] == '-' || text[j] == '+')
        j++;
    if (text[j] == '0' && j + 2 < len && (text[j + 1] == 'x' || text[j + 1] == 'X') &&
        isxdigit((unsigned char)text[j + 2])) {
        n.hex = 1;
        for (j += 2; j < len && isxdigit((unsigned char)text[j]); j++)
            ;
    } else {
        while (j < len && isdigit((unsigned char)text[j]))
            j++;
        if (j < len && text[j] == '.') {
            n.is_float = 1;
            for (j++; j < len && isdigit((unsigned char)text[j]); j++)
                ;
        }
        if (j < len && (text[j] == 'e' || text[j] == 'E')) {
            size_t e = j + 1;
            if (e < len && (text[e] == '-' || text[e] == '+'))
                e++;
            if (e < len && isdigit((unsigned char)text[e])) {
                n.is_float = 1;
                for (j = e; j < len && isdigit((unsigned char)text[j]); j++)
                    ;
            }
        }
    }
    n.digits_end = j;
    if (!n.is_float && j < len && text[j] == 'L') {
        n.suffix = 1;
        j += (j + 1 < len && text[j + 1] == 'L') ? 2 : 1;
    }
    n.end = j;
    return n;
}

/* Copies the literal n at text[start] into out: as it is, with an L suffix
 * when it needs more than 32 bits, or as a float when it does not fit in 64
 * bits. Floats and signed hex literals are copied as they are. */
static void copy_number(const char *text, size_t start, const literal *n, buf *out)
{
    if (n->is_float || (n->hex && text[start] != '0')) {
        sc_buf_add(out, text + start, n->end - start);
        return;
    }
    char lit[128];
    size_t nlit = n->digits_end - start;
    if (nlit >= sizeof lit) {
        nlit = sizeof lit - 1;
    }
    memcpy(lit, text + start, nlit);
    lit[nlit] = '\0';
    errno = 0;
    int too_big = 0, needs_64 = 0;
    if (n->hex) {
        unsigned long long u = strtoull(lit, NULL, 16);
        too_big = errno == ERANGE || u > (unsigned long long)LLONG_MAX ||
                  n->digits_end - start >= sizeof lit;
        needs_64 = u > 0x7fffffffULL;
    } else {
        long long v = strtoll(lit, NULL, 10);
        too_big = errno == ERANGE || n->digits_end - start >= sizeof lit;
        needs_64 = v > INT_MAX || v < INT_MIN;
    }
    if (too_big) {
        /* a float, which every integer key reports as out of range */
        char f[64];
        double d = 0;
        if (n->hex)
            for (const char *p = lit + 2; *p != '\0'; p++)
                d = d * 16 +
                    (isdigit((unsigned char)*p) ? *p - '0' : tolower((unsigned char)*p) - 'a' + 10);
        else
            d = strtod(lit, NULL);
        snprintf(f, sizeof f, "%.17g", d);
        if (strpbrk(f, ".e") == NULL)
            sc_cat(f, sizeof f, ".0");
        sc_buf_str(out, f);
        return;
    }
    sc_buf_add(out, text + start, n->end - start);
    if (needs_64 && !n->suffix)
        sc_buf_str(out, "L");
}

/* Copies text into out, rewriting integer literals that libconfig 1.5
 * would wrap. On a problem returns the 1-based line and sets *what. */
static int prescan(const char *text, size_t len, buf *out, const char **what)
{
    int line = 1;
    size_t i = 0;
    if (memchr(text, '\0', len) != NULL) {
        const char *z = memchr(text, '\0', len);
        for (const char *p = text; p < z; p++)
            line += *p == '\n';
        *what = "the file contains a NUL byte";
        return line;
    }
    while (i < len) {
        unsigned char ch = (unsigned char)text[i];
        size_t start = i;
        if (ch == '"') {
            for (i++; i < len && text[i] != '"'; i++) {
                if (text[i] == '\\' && i + 1 < len)
                    i++;
                line += text[i] == '\n';
            }
            if (i < len)
                i++;
        } else if (ch == '#' || (ch == '/' && i + 1 < len && text[i + 1] == '/')) {
            while (i < len && text[i] != '\n')
                i++;
        } else if (ch == '/' && i + 1 < len && text[i + 1] == '*') {
            for (i += 2; i < len && !(text[i] == '*' && i + 1 < len && text[i + 1] == '/'); i++)
                line += text[i] == '\n';
            i = i < len ? i + 2 : len;
        } else if (ch == '@') {
            if (strncmp(text + i, "@include", 8) == 0) {
                *what = "@include is not supported: a scene file is self-contained";
                return line;
            }
            i++;
        } else if (is_name_start(ch)) {
            while (i < len && is_name_char((unsigned char)text[i]))
                i++;
        } else if (starts_number(text, len, i)) {
            literal n = scan_number(text, len, i);
            copy_number(text, start, &n, out);
            i = n.end;
            continue;
        } else {
            line += ch == '\n';
            i++;
        }
        sc_buf_add(out, text + start, i - start);
    }
    return 0;
}

/* The dotted key path (list items as [N]) of what line `at` sets, up to
 * its first array (array) or else its first ';', into out: the groups { }, lists ( ) and arrays
 * [ ] open there, and the name being set, as libconfig reads them (strings
 * and comments skipped). "" when the line names nothing. */
static void key_path_at(const char *text, size_t len, int at, int array, char *out, size_t cap)
{
    enum { DEPTH = 16 };
    char names[DEPTH][64];
    int item[DEPTH], in_list[DEPTH], depth = 0, line = 1;
    char pending[64] = "";
    for (size_t i = 0; i < len; i++) {
        unsigned char ch = (unsigned char)text[i];
        if ((ch == '\n' && ++line > at) || (line == at && ch == (array ? '[' : ';'))) {
            break; /* on the line: up to its array (array), else its first ';' */
        } else if (ch == '"') {
            for (i++; i < len && text[i] != '"'; i++)
                i += text[i] == '\\' && i + 1 < len;
        } else if (ch == '#' || (ch == '/' && i + 1 < len && text[i + 1] == '/')) {
            while (i + 1 < len && text[i + 1] != '\n')
                i++;
        } else if (ch == '/' && i + 1 < len && text[i + 1] == '*') {
            for (i += 2; i + 1 < len && !(text[i] == '*' && text[i + 1] == '/'); i++)
                line += text[i] == '\n';
            i++;
        } else if (is_name_start(ch) && (i == 0 || !is_name_char((unsigned char)text[i - 1]))) {
            size_t j = i, k;
            while (j < len && is_name_char((unsigned char)text[j]))
                j++;
            for (k = j; k < len && (text[k] == ' ' || text[k] == '\t'); k++)
                ;
            if (k < len && (text[k] == '=' || text[k] == ':')) /* a name, not a word */
                snprintf(pending, sizeof pending, "%.*s", (int)(j - i), text + i);
            i = j - 1;
        } else if (ch == '{' || ch == '(' || ch == '[') {
            if (depth < DEPTH) {
                if (depth > 0 && in_list[depth - 1])
                    snprintf(names[depth], sizeof names[depth], "[%d]", item[depth - 1]);
                else
                    snprintf(names[depth], sizeof names[depth], "%s", pending);
                item[depth] = 0;
                in_list[depth] = ch != '{';
            }
            depth++;
            pending[0] = '\0';
        } else if (ch == '}' || ch == ')' || ch == ']') {
            depth -= depth > 0;
            pending[0] = '\0';
        } else if (ch == ',' && depth > 0 && depth <= DEPTH && in_list[depth - 1]) {
            item[depth - 1]++;
        } else if (ch == ';') {
            pending[0] = '\0';
        }
    }
    char path[256] = "", up[256];
    const int open = depth < DEPTH ? depth : DEPTH; /* the groups deeper are not named */
    for (int d = 0; d <= open; d++) {
        const char *name = d < open ? names[d] : pending;
        snprintf(up, sizeof up, "%s", path);
        if (name[0] != '\0')
            sc_join(path, sizeof path, up, name);
    }
    snprintf(out, cap, "%s", path);
}

void sc_syntax_hint(const char *msg, const char *line, size_t n, char *out, size_t cap)
{
    out[0] = '\0';
    if (strstr(msg, "mismatched element type") != NULL) {
        snprintf(out, cap,
                 ": the items of an array [ ] must all be of one type: write floats with a "
                 "point (1.0, not 1), or use a list ( ) to mix numbers and words, as in "
                 "( 5.0, \"end\" )");
        return;
    }
    /* NAME = WORD; with WORD a bare word: libconfig has no unquoted strings */
    size_t i = 0, name, word, word_end;
    while (i < n && is_name_char((unsigned char)line[i]))
        i++;
    name = i;
    while (i < n && (line[i] == ' ' || line[i] == '\t'))
        i++;
    if (name == 0 || i >= n || (line[i] != '=' && line[i] != ':'))
        return;
    for (i++; i < n && (line[i] == ' ' || line[i] == '\t'); i++)
        ;
    word = i;
    while (i < n && is_name_char((unsigned char)line[i]))
        i++;
    word_end = i;
    if (word_end == word || !is_name_start((unsigned char)line[word]) ||
        (word_end - word == 4 && strncmp(line + word, "true", 4) == 0) ||
        (word_end - word == 5 && strncmp(line + word, "false", 5) == 0))
        return;
    snprintf(out, cap, "; words are written in quotes: %.*s = \"%.*s\";", (int)name, line,
             (int)(word_end - word), line + word);
}

/* Reads text into a fresh libconfig tree; reports syntax errors as
 * "FILE:LINE: message". */
int sc_parse_text(const char *name, const char *text, size_t len, config_t *cfg, anet_error *err,
                  const char *set_item)
{
    buf b = {0};
    const char *what = NULL;
    int line = prescan(text, len, &b, &what);
    config_init(cfg);
    if (b.oom) {
        free(b.p);
        return sc_report(err, ANET_ENOMEM, "%s: out of memory", name);
    }
    if (line > 0) {
        free(b.p);
        if (set_item)
            return sc_report(err, ANET_EINPUT, "--set '%s': %s", set_item, what);
        return sc_report(err, ANET_EINPUT, "%s:%d: %s", name, line, what);
    }
    int ok = config_read_string(cfg, b.p ? b.p : "");
    free(b.p);
    if (ok == CONFIG_TRUE)
        return ANET_OK;
    if (set_item != NULL)
        return ANET_EINPUT; /* the caller words it */
    /* the offending line, for context */
    int eline = config_error_line(cfg);
    const char *p = text;
    for (int l = 1; l < eline && p != NULL; l++) {
        p = memchr(p, '\n', len - (size_t)(p - text));
        if (p != NULL)
            p++;
    }
    const char *msg = config_error_text(cfg) ? config_error_text(cfg) : "syntax error";
    char ctxt[96] = "", hint[200] = "", key[256] = "", at[260] = "";
    if (p != NULL && eline > 0) {
        while (*p == ' ' || *p == '\t')
            p++;
        size_t n = strcspn(p, "\r\n");
        if (n > 0) {
            sc_syntax_hint(msg, p, n, hint, sizeof hint);
            if (n > 60)
                n = 60;
            snprintf(ctxt, sizeof ctxt, " (the line reads: %.*s%s)", (int)n, p,
                     strcspn(p, "\r\n") > 60 ? "..." : "");
        }
        key_path_at(text, len, eline, strstr(msg, "mismatched element type") != NULL, key,
                    sizeof key);
        if (key[0] != '\0')
            snprintf(at, sizeof at, " %s:", key);
    }
    return sc_report(err, ANET_EINPUT, "%s:%d:%s %s%s%s", name, eline, at, msg, hint, ctxt);
}
