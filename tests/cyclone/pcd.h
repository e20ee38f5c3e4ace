/* A PCD file (PCL's point cloud format, https://pcl.readthedocs.io/projects/tutorials/en/latest/pcd_file_format.html)
 * read in plain C for the Cyclone DDS client: fields x y z and rgb or rgba, DATA ascii, binary or
 * binary_compressed (LZF). No PCL here: the client is a foreign DDS program. */
#ifndef SMX_CYCLONE_PCD_H
#define SMX_CYCLONE_PCD_H

#include <stddef.h>
#include <stdint.h>

typedef struct pcd_cloud
{
    uint32_t width, height;
    float *xyz;   /* 3 * width * height, NaN where the file has NaN */
    uint8_t *rgb; /* 3 * width * height (0 when the file has no colour) */
} pcd_cloud;

/* 0 on success; otherwise -1 with a message naming the file and what is wrong in `error`. */
int pcd_read(const char *path, pcd_cloud *out, char *error, size_t error_size);
void pcd_free(pcd_cloud *c);

/* LZF decompression (the format of PCL's binary_compressed data); the number of bytes written, or
 * 0 when `in` is not valid LZF or does not fit in `out_size`. */
size_t lzf_decompress(const uint8_t *in, size_t in_size, uint8_t *out, size_t out_size);

#endif
