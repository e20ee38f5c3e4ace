#include "pcd.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

size_t lzf_decompress(const uint8_t *in, size_t in_size, uint8_t *out, size_t out_size)
{
    const uint8_t *ip = in, *in_end = in + in_size;
    uint8_t *op = out, *out_end = out + out_size;
    while (ip < in_end) {
        unsigned ctrl = *ip++;
        if (ctrl < 32) { /* a literal run of ctrl + 1 bytes */
            size_t len = ctrl + 1;
            if (ip + len > in_end || op + len > out_end) return 0;
            memcpy(op, ip, len);
            op += len;
            ip += len;
        } else { /* a back reference: length (3 bits, extended by a byte when 7) + 2, offset 13 bits + 1 */
            size_t len = ctrl >> 5;
            if (len == 7) {
                if (ip >= in_end) return 0;
                len += *ip++;
            }
            if (ip >= in_end) return 0;
            size_t back = ((size_t)(ctrl & 0x1f) << 8) + *ip++ + 1;
            len += 2;
            if (back > (size_t)(op - out) || op + len > out_end) return 0;
            const uint8_t *ref = op - back;
            for (size_t i = 0; i < len; ++i) *op++ = *ref++; /* may overlap: byte by byte */
        }
    }
    return (size_t)(op - out);
}

enum { MAX_FIELDS = 32 };

typedef struct field
{
    char name[32];
    int size, count;
    char type;
    size_t offset; /* in a point record (binary) */
} field;

static int fail(char *error, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(error, n, fmt, ap);
    va_end(ap);
    return -1;
}

/* The value of one field of one point as float (x, y, z) or as packed rgb bits. */
static float as_float(const uint8_t *p, char type, int size)
{
    if (type == 'F' && size == 4) {
        float f;
        memcpy(&f, p, 4);
        return f;
    }
    if (type == 'F' && size == 8) {
        double d;
        memcpy(&d, p, 8);
        return (float)d;
    }
    return NAN;
}

static void store_rgb(uint8_t *dst, const uint8_t *p, int size)
{
    uint32_t v = 0;
    memcpy(&v, p, size < 4 ? (size_t)size : 4);
    /* PCL packs rgb(a) as 0xAARRGGBB in a little-endian uint32 (or its float bits). */
    dst[0] = (uint8_t)(v >> 16);
    dst[1] = (uint8_t)(v >> 8);
    dst[2] = (uint8_t)v;
}

int pcd_read(const char *path, pcd_cloud *out, char *error, size_t error_size)
{
    memset(out, 0, sizeof *out);
    FILE *f = fopen(path, "rb");
    if (!f) return fail(error, error_size, "%s: cannot open", path);
    field fields[MAX_FIELDS];
    int nfields = 0, line_no = 0;
    long points = -1;
    char data[32] = "";
    char line[4096];
    while (!data[0] && fgets(line, sizeof line, f)) {
        ++line_no;
        char *tok = strtok(line, " \t\r\n");
        if (!tok || tok[0] == '#') continue;
        if (!strcmp(tok, "FIELDS")) {
            while ((tok = strtok(NULL, " \t\r\n")) && nfields < MAX_FIELDS) {
                memset(&fields[nfields], 0, sizeof(field));
                snprintf(fields[nfields].name, sizeof fields[nfields].name, "%s", tok);
                fields[nfields].count = 1;
                ++nfields;
            }
        } else if (!strcmp(tok, "SIZE") || !strcmp(tok, "TYPE") || !strcmp(tok, "COUNT")) {
            for (int i = 0; i < nfields; ++i) {
                char *v = strtok(NULL, " \t\r\n");
                if (!v) { fclose(f); return fail(error, error_size, "%s:%d: %s has fewer entries than FIELDS", path, line_no, line); }
                if (line[0] == 'S') fields[i].size = atoi(v);
                else if (line[0] == 'T') fields[i].type = v[0];
                else fields[i].count = atoi(v);
            }
        } else if (!strcmp(tok, "WIDTH")) {
            out->width = (uint32_t)strtoul(strtok(NULL, " \t\r\n"), NULL, 10);
        } else if (!strcmp(tok, "HEIGHT")) {
            out->height = (uint32_t)strtoul(strtok(NULL, " \t\r\n"), NULL, 10);
        } else if (!strcmp(tok, "POINTS")) {
            points = strtol(strtok(NULL, " \t\r\n"), NULL, 10);
        } else if (!strcmp(tok, "DATA")) {
            tok = strtok(NULL, " \t\r\n");
            snprintf(data, sizeof data, "%s", tok ? tok : "?");
        }
    }
    if (!data[0]) { fclose(f); return fail(error, error_size, "%s: no DATA line", path); }
    if (points < 0) points = (long)out->width * out->height;
    if (points != (long)out->width * out->height || points <= 0) {
        fclose(f);
        return fail(error, error_size, "%s: POINTS %ld is not WIDTH %u x HEIGHT %u", path, points, out->width, out->height);
    }
    int ix = -1, iy = -1, iz = -1, irgb = -1;
    size_t record = 0;
    for (int i = 0; i < nfields; ++i) {
        fields[i].offset = record;
        record += (size_t)fields[i].size * fields[i].count;
        if (!strcmp(fields[i].name, "x")) ix = i;
        if (!strcmp(fields[i].name, "y")) iy = i;
        if (!strcmp(fields[i].name, "z")) iz = i;
        if (!strcmp(fields[i].name, "rgb") || !strcmp(fields[i].name, "rgba")) irgb = i;
    }
    if (ix < 0 || iy < 0 || iz < 0) { fclose(f); return fail(error, error_size, "%s: FIELDS without x, y and z", path); }

    const size_t n = (size_t)points;
    out->xyz = malloc(3 * n * sizeof(float));
    out->rgb = calloc(3 * n, 1);
    uint8_t *raw = NULL;
    int status = 0;
    if (!strcmp(data, "ascii")) {
        for (size_t p = 0; p < n && !status; ++p) {
            for (int i = 0; i < nfields; ++i) {
                for (int c = 0; c < fields[i].count; ++c) {
                    char word[64];
                    if (fscanf(f, "%63s", word) != 1) { status = fail(error, error_size, "%s: ascii data ends at point %zu of %zu", path, p, n); break; }
                    if (c) continue;
                    if (i == ix || i == iy || i == iz) out->xyz[3 * p + (i == ix ? 0 : i == iy ? 1 : 2)] = strtof(word, NULL);
                    if (i == irgb) {
                        float fv = strtof(word, NULL);
                        uint32_t bits;
                        if (fields[i].type == 'F') memcpy(&bits, &fv, 4);
                        else bits = (uint32_t)strtoul(word, NULL, 10);
                        store_rgb(out->rgb + 3 * p, (const uint8_t *)&bits, 4);
                    }
                }
            }
        }
    } else if (!strcmp(data, "binary") || !strcmp(data, "binary_compressed")) {
        raw = malloc(record * n);
        int compressed = data[6] == '_';
        if (compressed) {
            uint32_t sizes[2];
            if (fread(sizes, 4, 2, f) != 2) { status = fail(error, error_size, "%s: binary_compressed without its sizes", path); }
            else if (sizes[1] != record * n) {
                status = fail(error, error_size, "%s: binary_compressed holds %u bytes, expected %zu", path, sizes[1], record * n);
            } else {
                uint8_t *packed = malloc(sizes[0]);
                if (fread(packed, 1, sizes[0], f) != sizes[0]) status = fail(error, error_size, "%s: compressed data cut short", path);
                else if (lzf_decompress(packed, sizes[0], raw, record * n) != record * n)
                    status = fail(error, error_size, "%s: compressed data is not valid LZF", path);
                free(packed);
            }
        } else if (fread(raw, record, n, f) != n) {
            status = fail(error, error_size, "%s: binary data cut short", path);
        }
        for (size_t p = 0; p < n && !status; ++p) {
            /* binary: point after point; binary_compressed: field after field (PCL's layout). */
            const uint8_t *at[MAX_FIELDS];
            for (int i = 0; i < nfields; ++i) {
                const size_t w = (size_t)fields[i].size * fields[i].count;
                at[i] = compressed ? raw + fields[i].offset * n + p * w : raw + p * record + fields[i].offset;
            }
            out->xyz[3 * p] = as_float(at[ix], fields[ix].type, fields[ix].size);
            out->xyz[3 * p + 1] = as_float(at[iy], fields[iy].type, fields[iy].size);
            out->xyz[3 * p + 2] = as_float(at[iz], fields[iz].type, fields[iz].size);
            if (irgb >= 0) store_rgb(out->rgb + 3 * p, at[irgb], fields[irgb].size);
        }
    } else {
        status = fail(error, error_size, "%s: DATA %s is not ascii, binary or binary_compressed", path, data);
    }
    free(raw);
    fclose(f);
    if (status) pcd_free(out);
    return status;
}

void pcd_free(pcd_cloud *c)
{
    free(c->xyz);
    free(c->rgb);
    c->xyz = NULL;
    c->rgb = NULL;
}
