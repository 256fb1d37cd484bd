#include "gains.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  const char *path;
  char *err;
  size_t err_len;
} load_ctx;

static int fail(const load_ctx *c, const char *field, const char *value, const char *reason) {
  snprintf(c->err, c->err_len, "%s: field '%s'%s%s: %s", c->path, field, value[0] ? " = " : "", value, reason);
  return -1;
}

static char *read_file(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 1 << 16, n = 0;
  char *buf = malloc(cap);
  while (buf) {
    n += fread(buf + n, 1, cap - n - 1, f);
    if (n < cap - 1) break;
    char *bigger = realloc(buf, cap *= 2);
    if (!bigger) free(buf);
    buf = bigger;
  }
  fclose(f);
  if (buf) buf[n] = '\0';
  *len = n;
  return buf;
}

/* The object at a dotted path ("sampled.controller"), or NULL. */
static const cJSON *at(const cJSON *root, const char *dotted) {
  char key[64];
  const cJSON *node = root;
  while (node && *dotted) {
    size_t n = strcspn(dotted, ".");
    if (n >= sizeof key) return NULL;
    memcpy(key, dotted, n);
    key[n] = '\0';
    node = cJSON_IsObject(node) ? cJSON_GetObjectItemCaseSensitive(node, key) : NULL;
    dotted += n + (dotted[n] == '.');
  }
  return node;
}

/* Reads the rows x cols matrix `section.key` into `out` (row-major, `stride` per row). */
static int read_matrix(const load_ctx *c, const cJSON *root, const char *section, const char *key, int rows,
                       int cols, int stride, double *out) {
  char field[96], text[48];
  snprintf(field, sizeof field, "%s.%s", section, key);
  const cJSON *m = at(root, field);
  if (!m) return fail(c, field, "", "missing matrix");
  if (!cJSON_IsArray(m) || cJSON_GetArraySize(m) != rows) {
    snprintf(text, sizeof text, "%d rows", cJSON_IsArray(m) ? cJSON_GetArraySize(m) : 0);
    char reason[64];
    snprintf(reason, sizeof reason, "must be a %dx%d matrix (list of rows)", rows, cols);
    return fail(c, field, text, reason);
  }
  for (int i = 0; i < rows; ++i) {
    const cJSON *row = cJSON_GetArrayItem(m, i);
    char rfield[112];
    snprintf(rfield, sizeof rfield, "%s[%d]", field, i);
    if (!cJSON_IsArray(row) || cJSON_GetArraySize(row) != cols) {
      snprintf(text, sizeof text, "%d numbers", cJSON_IsArray(row) ? cJSON_GetArraySize(row) : 0);
      char reason[64];
      snprintf(reason, sizeof reason, "must be a row of %d numbers", cols);
      return fail(c, rfield, text, reason);
    }
    for (int k = 0; k < cols; ++k) {
      const cJSON *v = cJSON_GetArrayItem(row, k);
      char efield[128];
      snprintf(efield, sizeof efield, "%s[%d]", rfield, k);
      if (!cJSON_IsNumber(v)) return fail(c, efield, cJSON_IsString(v) ? v->valuestring : "", "must be a number");
      if (!isfinite(v->valuedouble)) return fail(c, efield, "", "must be finite");
      out[i * stride + k] = v->valuedouble;
    }
  }
  return 0;
}

static int read_all(const load_ctx *c, const cJSON *root, cyc_gains *g) {
  const cJSON *format = at(root, "format");
  if (!cJSON_IsString(format) || strcmp(format->valuestring, "aftc-gains") != 0) {
    return fail(c, "format", cJSON_IsString(format) ? format->valuestring : "", "must be 'aftc-gains'");
  }
  const cJSON *rate = at(root, "sampled.rate_hz");
  if (!rate) return fail(c, "sampled.rate_hz", "", "missing (aftc-design writes the sampled gains)");
  if (!cJSON_IsNumber(rate) || !(rate->valuedouble > 0) || !(rate->valuedouble <= 1e6)) {
    char text[48];
    snprintf(text, sizeof text, "%.17g", cJSON_IsNumber(rate) ? rate->valuedouble : 0.0);
    return fail(c, "sampled.rate_hz", text, "must be a number in (0, 1e6] Hz");
  }
  g->rate_hz = rate->valuedouble;
  const cJSON *ad = at(root, "sampled.controller.Ad");
  g->order = cJSON_IsArray(ad) ? cJSON_GetArraySize(ad) : 0;
  if (g->order > CYC_MAX_ORDER) {
    char text[48];
    snprintf(text, sizeof text, "%d rows", g->order);
    return fail(c, "sampled.controller.Ad", text, "Controller I of more states than this program holds (CYC_MAX_ORDER)");
  }
  const int n = g->order;
  if (read_matrix(c, root, "sampled.controller", "Ad", n, n, CYC_MAX_ORDER, &g->Ad[0][0]) ||
      read_matrix(c, root, "sampled.controller", "Bd", n, CYC_NY, CYC_NY, &g->Bd[0][0]) ||
      read_matrix(c, root, "sampled.controller", "Cd", CYC_NU, n, CYC_MAX_ORDER, &g->Cd[0][0]) ||
      read_matrix(c, root, "sampled.controller", "Dd", CYC_NU, CYC_NY, CYC_NY, &g->Dd[0][0]) ||
      read_matrix(c, root, "observer", "M", CYC_NU, CYC_NU, CYC_NU, &g->M[0][0])) {
    return -1;
  }
  return 0;
}

int cyc_load_gains(const char *path, cyc_gains *g, char *err, size_t err_len) {
  const load_ctx c = {path, err, err_len};
  size_t len = 0;
  char *text = read_file(path, &len);
  if (!text) return fail(&c, "<file>", "", "cannot read the file");
  cJSON *root = cJSON_ParseWithLength(text, len);
  int rc;
  if (!root) {
    char near[40];
    snprintf(near, sizeof near, "%.30s", cJSON_GetErrorPtr() ? cJSON_GetErrorPtr() : "");
    rc = fail(&c, "<root>", near, "not valid JSON (write the gains with aftc-design --out gains.json)");
  } else {
    memset(g, 0, sizeof *g);
    rc = read_all(&c, root, g);
  }
  cJSON_Delete(root);
  free(text);
  return rc;
}
