/*
 * vti.c: VTK XML ImageData snapshots of sigma (see vti.h).
 *
 * Invariant: the appended section is exactly what vtkXMLImageDataReader
 * expects of vtkZLibDataCompressor with UInt64 headers: a header of
 * (number of blocks, uncompressed block size, uncompressed size of a
 * partial last block or 0 when the last block is full, compressed size of
 * each block), all little-endian UInt64, then the zlib streams back to back.
 * The uncompressed data is sigma in VTK cell order (x fastest), reordered
 * from the lattice's z-fastest layout one block at a time, so a snapshot
 * never needs a second lattice-sized buffer. The file appears at PATH only
 * complete: it is built in PATH.tmp, synced and renamed (atomic_file.h).
 */
#define _POSIX_C_SOURCE 200809L

#include "drumca/vti.h"

#include <errno.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "atomic_file.h"
#include "drumca/version.h"

/* VTK's own default block size, so readers see the layout they are tuned
 * for; the header costs 8 bytes per 32 KiB. */
enum { VTI_BLOCK = 32768 };

static void put_u64le(unsigned char *p, uint64_t v) {
  for (int i = 0; i < 8; i++)
    p[i] = (unsigned char)(v >> (8 * i));
}

/* ----------------------------------------------------------- writer -- */

/* Fills out with the next n points in VTK order of the slices y_lo <= y <
 * y_hi, starting at (*x, *y, *z) and advancing it. */
static void gather(const drumca_lattice *lat, int y_lo, int y_hi,
                   unsigned char *out, size_t n, int *x, int *y, int *z) {
  const size_t ny = (size_t)lat->ny, nz = (size_t)lat->nz;
  int cx = *x, cy = *y, cz = *z;
  for (size_t i = 0; i < n; i++) {
    out[i] = lat->sigma[((size_t)cx * ny + (size_t)cy) * nz + (size_t)cz];
    if (++cx == lat->nx) {
      cx = 0;
      if (++cy == y_hi) {
        cy = y_lo;
        cz++;
      }
    }
  }
  *x = cx;
  *y = cy;
  *z = cz;
}

/* FieldData: one array of one tuple per value, in ASCII (VTK reads an
 * inline ASCII array in a compressed file; these are a few bytes). */
static bool field_int(FILE *f, const char *type, const char *name,
                      long long v) {
  return fprintf(f,
                 "      <DataArray type=\"%s\" Name=\"%s\" "
                 "NumberOfTuples=\"1\" format=\"ascii\">%lld</DataArray>\n",
                 type, name, v) >= 0;
}

static bool field_real(FILE *f, const char *name, double v) {
  /* The shortest of %.15g .. %.17g that reads back as v: 0.4, not
   * 0.40000000000000002, in ParaView's spreadsheet. */
  char text[40];
  for (int digits = 15; digits <= 17; digits++) {
    snprintf(text, sizeof text, "%.*g", digits, v);
    if (strtod(text, NULL) == v)
      break;
  }
  return fprintf(f,
                 "      <DataArray type=\"Float64\" Name=\"%s\" "
                 "NumberOfTuples=\"1\" format=\"ascii\">%s</DataArray>\n",
                 name, text) >= 0;
}

/* VTK's ASCII string array: each byte as a number, then 0. */
static bool field_text(FILE *f, const char *name, const char *v) {
  bool ok = fprintf(f,
                    "      <Array type=\"String\" Name=\"%s\" "
                    "NumberOfTuples=\"1\" format=\"ascii\">",
                    name) >= 0;
  for (const unsigned char *c = (const unsigned char *)v; ok && *c; c++)
    ok = fprintf(f, "%u ", (unsigned)*c) >= 0;
  return ok && fputs("0</Array>\n", f) >= 0;
}

/* The step and the model's parameters under the names of run.json's
 * "parameters" (docs/observables.md, "Snapshots"), so that a snapshot
 * opened alone in ParaView says what it is. */
static bool write_field_data(FILE *f, const drumca_vti_meta *m) {
  const drumca_params *p = m->model;
  bool ok = fputs("    <FieldData>\n", f) >= 0 &&
            field_int(f, "Int64", "step", m->step) &&
            field_text(f, "drumca-version", DRUMCA_VERSION);
  if (ok && p != NULL) {
    char seed[32];
    snprintf(seed, sizeof seed, "%llu", (unsigned long long)p->seed);
    ok = field_int(f, "Int32", "nx", p->nx) &&
         field_int(f, "Int32", "ny", p->ny) &&
         field_int(f, "Int32", "nz", p->nz) &&
         field_int(f, "Int32", "h0", drumca_params_h0(p)) &&
         (p->h0 >= 0 || field_real(f, "fill", p->fill)) &&
         field_real(f, "faa", p->faa) && field_real(f, "fab", p->fab) &&
         field_real(f, "fbb", p->fbb) && field_int(f, "Int64", "r", p->r) &&
         field_real(f, "lambda", p->lambda) &&
         /* UInt64 in full: the seed may exceed Int64 (and 2^53). */
         fprintf(f,
                 "      <DataArray type=\"UInt64\" Name=\"seed\" "
                 "NumberOfTuples=\"1\" format=\"ascii\">%s</DataArray>\n",
                 seed) >= 0 &&
         field_text(f, "end-wall", drumca_wall_name(p->end_wall)) &&
         field_text(f, "x-wall", drumca_wall_name(p->x_wall)) &&
         field_text(f, "floor", drumca_wall_name(p->floor)) &&
         field_text(f, "slide-unit", drumca_slide_unit_name(p->slide_unit)) &&
         field_int(f, "Int32", "relax-cap", p->relax_cap) &&
         field_text(f, "friction-side",
                    drumca_friction_side_name(p->friction_side)) &&
         field_text(f, "self-term", p->self_term ? "on" : "off") &&
         field_int(f, "Int32", "sectors", m->sectors);
  }
  return ok && fputs("    </FieldData>\n", f) >= 0;
}

/* The XML before the appended data, for the cells y0 .. y1 along y: their
 * points run to y1 + 1. A piece's whole extent is its own, as before, so
 * that it also opens alone. */
static bool write_xml_head(FILE *f, const drumca_lattice *lat, int y0, int y1,
                           const drumca_vti_meta *meta) {
  if (fprintf(f,
              "<?xml version=\"1.0\"?>\n"
              "<VTKFile type=\"ImageData\" version=\"1.0\" "
              "byte_order=\"LittleEndian\" header_type=\"UInt64\" "
              "compressor=\"vtkZLibDataCompressor\">\n"
              "  <ImageData WholeExtent=\"0 %d %d %d 0 %d\" Origin=\"0 0 0\" "
              "Spacing=\"1 1 1\">\n",
              lat->nx, y0, y1 + 1, lat->nz) < 0)
    return false;
  if (meta != NULL && !write_field_data(f, meta))
    return false;
  return fprintf(f,
                 "    <Piece Extent=\"0 %d %d %d 0 %d\">\n"
                 "      <PointData>\n"
                 "      </PointData>\n"
                 "      <CellData Scalars=\"sigma\">\n"
                 "        <DataArray type=\"UInt8\" Name=\"sigma\" "
                 "format=\"appended\" offset=\"0\"/>\n"
                 "      </CellData>\n"
                 "    </Piece>\n"
                 "  </ImageData>\n"
                 "  <AppendedData encoding=\"raw\">\n"
                 "   _",
                 lat->nx, y0, y1 + 1, lat->nz) >= 0;
}

drumca_status drumca_vti_write(const char *path, const drumca_lattice *lat,
                               const drumca_vti_meta *meta, drumca_error *err) {
  if (lat == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "vti %s: no lattice to write",
                       path != NULL ? path : "");
  return drumca_vti_write_slices(path, lat, 0, lat->ny, 0, meta, err);
}

drumca_status drumca_vti_write_slices(const char *path,
                                      const drumca_lattice *lat, int y_lo,
                                      int y_hi, int y_origin,
                                      const drumca_vti_meta *meta,
                                      drumca_error *err) {
  if (path == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "vti: no path given");
  if (lat == NULL || lat->sigma == NULL || lat->nx <= 0 || lat->ny <= 0 ||
      lat->nz <= 0 || y_lo < 0 || y_hi > lat->ny || y_lo >= y_hi ||
      y_origin < 0)
    return drumca_fail(err, DRUMCA_EINVAL, "vti %s: no lattice to write", path);

  /* The lattice was allocated, so its cell count fits size_t. */
  const size_t total =
      (size_t)lat->nx * (size_t)(y_hi - y_lo) * (size_t)lat->nz;
  const size_t nblocks = total / VTI_BLOCK + (total % VTI_BLOCK != 0);
  const size_t last = total % VTI_BLOCK;
  const uLong bound = compressBound(VTI_BLOCK);
  const size_t head_bytes = (3 + nblocks) * 8;

  /* Zeroed: the placeholder written first must not be uninitialised bytes
   * (valgrind memcheck flags them, rightly, though they are rewritten). */
  unsigned char *head = calloc(1, head_bytes);
  unsigned char *raw = malloc(VTI_BLOCK);
  unsigned char *packed = malloc((size_t)bound);
  if (head == NULL || raw == NULL || packed == NULL) {
    free(head);
    free(raw);
    free(packed);
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory writing %s", path);
  }
  put_u64le(head, (uint64_t)nblocks);
  put_u64le(head + 8, (uint64_t)VTI_BLOCK);
  put_u64le(head + 16, (uint64_t)last);

  drumca_atomic_file af;
  drumca_status st = drumca_atomic_open(&af, path, "wb", err);
  if (st != DRUMCA_OK)
    goto out;
  FILE *const f = af.f;

  long head_pos = -1;
  if (!write_xml_head(f, lat, y_origin, y_origin + (y_hi - y_lo) - 1, meta) ||
      (head_pos = ftell(f)) < 0 ||
      fwrite(head, 1, head_bytes, f) != head_bytes) {
    st = drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", af.tmp,
                     strerror(errno));
    goto fail;
  }

  /* The compressed sizes are known only after compressing, so the block
   * header written above is a placeholder, rewritten once all are known. */
  int x = 0, y = y_lo, z = 0;
  for (size_t b = 0; b < nblocks; b++) {
    const size_t n = (b + 1 < nblocks || last == 0) ? VTI_BLOCK : last;
    gather(lat, y_lo, y_hi, raw, n, &x, &y, &z);
    uLongf clen = bound;
    const int zr =
        compress2(packed, &clen, raw, (uLong)n, Z_DEFAULT_COMPRESSION);
    if (zr != Z_OK) {
      st = drumca_fail(err, zr == Z_MEM_ERROR ? DRUMCA_ENOMEM : DRUMCA_EIO,
                       "vti %s: zlib compress2 failed (%d)", path, zr);
      goto fail;
    }
    put_u64le(head + 24 + 8 * b, (uint64_t)clen);
    if (fwrite(packed, 1, (size_t)clen, f) != (size_t)clen) {
      st = drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", af.tmp,
                       strerror(errno));
      goto fail;
    }
  }
  if (fputs("\n  </AppendedData>\n</VTKFile>\n", f) < 0 ||
      fseek(f, head_pos, SEEK_SET) != 0 ||
      fwrite(head, 1, head_bytes, f) != head_bytes) {
    st = drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", af.tmp,
                     strerror(errno));
    goto fail;
  }
  st = drumca_atomic_commit(&af, err);
  goto out;

fail:
  drumca_atomic_abort(&af);
out:
  free(head);
  free(raw);
  free(packed);
  return st;
}

/* ------------------------------------------------------ parallel index -- */

drumca_status drumca_pvti_write(const char *path, int nx, int ny, int nz,
                                int n_pieces, const int *y_first,
                                const int *y_count, const char *const *sources,
                                drumca_error *err) {
  drumca_atomic_file af;
  drumca_status st = drumca_atomic_open(&af, path, "wb", err);
  if (st != DRUMCA_OK)
    return st;
  int ok = fprintf(af.f,
                   "<?xml version=\"1.0\"?>\n"
                   "<VTKFile type=\"PImageData\" version=\"1.0\" "
                   "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
                   "  <PImageData WholeExtent=\"0 %d 0 %d 0 %d\" "
                   "GhostLevel=\"0\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n"
                   "    <PCellData Scalars=\"sigma\">\n"
                   "      <PDataArray type=\"UInt8\" Name=\"sigma\"/>\n"
                   "    </PCellData>\n",
                   nx, ny, nz) >= 0;
  /* Cells belong to one piece each; neighbouring pieces share the plane of
   * points between them. */
  for (int i = 0; ok && i < n_pieces; i++)
    ok =
        fprintf(af.f, "    <Piece Extent=\"0 %d %d %d 0 %d\" Source=\"%s\"/>\n",
                nx, y_first[i], y_first[i] + y_count[i], nz, sources[i]) >= 0;
  ok = ok && fputs("  </PImageData>\n</VTKFile>\n", af.f) >= 0;
  if (!ok) {
    st = drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", af.tmp,
                     strerror(errno));
    drumca_atomic_abort(&af);
    return st;
  }
  return drumca_atomic_commit(&af, err);
}

/* --------------------------------------------------------- time series -- */

drumca_status drumca_pvd_write(const char *path, const long *steps, size_t n,
                               const char *const *suffixes, drumca_error *err) {
  drumca_atomic_file af;
  drumca_status st = drumca_atomic_open(&af, path, "w", err);
  if (st != DRUMCA_OK)
    return st;
  int bad = fputs("<?xml version=\"1.0\"?>\n"
                  "<VTKFile type=\"Collection\" version=\"0.1\" "
                  "byte_order=\"LittleEndian\">\n  <Collection>\n",
                  af.f) < 0;
  for (size_t i = 0; i < n && !bad; i++)
    bad = fprintf(af.f,
                  "    <DataSet timestep=\"%ld\" group=\"\" part=\"0\" "
                  "file=\"sigma_%ld%s\"/>\n",
                  steps[i], steps[i], suffixes[i]) < 0;
  bad = bad || fputs("  </Collection>\n</VTKFile>\n", af.f) < 0;
  if (bad) {
    st = drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", af.tmp,
                     strerror(errno));
    drumca_atomic_abort(&af);
    return st;
  }
  return drumca_atomic_commit(&af, err);
}
