/*
 * drumcamodule.c: the Python module `drumca` (python/README.md), a thin
 * layer over libdrumca's C API (sim.h, config.h, observe.h).
 *
 * A Sim is set up exactly as `drumca run` sets up one process
 * (src/cli/run_args.c, src/run/run_part.c run_part_start): every keyword is
 * given to drumca_config_set as text ("preset" first, then the others),
 * then drumca_config_validate, drumca_threads_check, drumca_sim_new,
 * drumca_sim_set_engine and drumca_sim_set_sectors, so every value passes
 * the library's own checks and a failure carries the library's message.
 *
 * Invariants: a live SimObject owns a valid sim and observer (both non-NULL
 * after a successful __init__, freed only in dealloc); the arrays that
 * `sigma` and `heights` return are read-only views of the lattice whose
 * base is the SimObject, so the lattice outlives them; `busy` is set (with
 * the GIL held) while a call works on the sim without the GIL, and every
 * call that touches the sim refuses to run while it is set; __init__ runs
 * once (a second call would free memory that views may still show).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <omp.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "drumca/config.h"
#include "drumca/observe.h"
#include "drumca/run.h"
#include "drumca/sim.h"
#include "drumca/status.h"
#include "io/text_file.h"

static PyObject *drumca_overflow_error; /* drumca.OverflowError */

typedef struct {
  PyObject_HEAD drumca_sim *sim;
  drumca_observer *obs;
  uint64_t accepted_at_last_observe;
  bool busy;
} SimObject;

/* The keywords are the settings of config.h's table, so that a setting
 * added there is a keyword here too: its flag's name with '_' for '-'
 * ("lambda_" for lambda, a Python keyword). Sim() takes the model's
 * settings (DRUMCA_SETTING_MODEL), run() those, a run's and force. */
static void keyword_of(const drumca_setting_info *s, char *buf, size_t size) {
  snprintf(buf, size, "%s%s", s->name,
           strcmp(s->name, "lambda") == 0 ? "_" : "");
  for (char *c = buf; *c; c++)
    if (*c == '-')
      *c = '_';
}

static bool takes(const drumca_setting_info *s, bool run) {
  return s->group == DRUMCA_SETTING_MODEL ||
         (run &&
          (s->group == DRUMCA_SETTING_RUN || strcmp(s->name, "force") == 0));
}

/* The setting of keyword k for Sim() (or run(), when `run`); NULL when it
 * takes no such keyword. */
static const char *setting_of(const char *k, bool run) {
  const drumca_setting_info *s;
  char kw[64];
  for (size_t i = 0; (s = drumca_config_setting(i)) != NULL; i++) {
    keyword_of(s, kw, sizeof kw);
    if (takes(s, run) && strcmp(k, kw) == 0)
      return s->name;
  }
  return NULL;
}

/* Raises the Python exception of a library failure. */
static void raise_status(drumca_status st, const drumca_error *err) {
  /* Every failing library call fills err (status.h); the fallback is for a
   * broken promise, not a case. */
  const char *msg =
      err->msg[0] != '\0' ? err->msg : "drumca failed without a message";
  switch (st) {
  case DRUMCA_ENOMEM:
    PyErr_SetString(PyExc_MemoryError, msg);
    break;
  case DRUMCA_EOVERFLOW:
    PyErr_SetString(drumca_overflow_error, msg);
    break;
  case DRUMCA_EIO:
    PyErr_SetString(PyExc_OSError, msg);
    break;
  default:
    PyErr_SetString(PyExc_ValueError, msg);
    break;
  }
}

/* The text drumca_config_set gets for a keyword's value: bools as on/off,
 * integers (anything with __index__) and floats as Python prints them
 * (repr: the shortest text that reads back to the same double), str as
 * itself, and when list_ok a list or tuple of these as their texts
 * joined by commas. A new reference to a str, or NULL with TypeError set. */
static PyObject *value_text(const char *fn, const char *keyword, PyObject *v,
                            bool list_ok) {
  /* A list or tuple (snapshot_at's steps): its items' texts joined by
   * commas, the flag's own form. */
  if (list_ok && (PyList_Check(v) || PyTuple_Check(v))) {
    PyObject *seq = PySequence_Fast(v, "");
    if (seq == NULL)
      return NULL;
    const Py_ssize_t n = PySequence_Fast_GET_SIZE(seq);
    PyObject *texts = PyList_New(n);
    for (Py_ssize_t i = 0; texts != NULL && i < n; i++) {
      PyObject *item = PySequence_Fast_GET_ITEM(seq, i);
      PyObject *t = value_text(fn, keyword, item, false);
      if (t == NULL) {
        Py_CLEAR(texts);
        break;
      }
      PyList_SET_ITEM(texts, i, t);
    }
    Py_DECREF(seq);
    if (texts == NULL)
      return NULL;
    PyObject *comma = PyUnicode_FromString(",");
    PyObject *joined = comma != NULL ? PyUnicode_Join(comma, texts) : NULL;
    Py_XDECREF(comma);
    Py_DECREF(texts);
    return joined;
  }
  if (PyBool_Check(v))
    return PyUnicode_FromString(v == Py_True ? "on" : "off");
  if (PyUnicode_Check(v)) {
    Py_INCREF(v);
    return v;
  }
  if (PyFloat_Check(v))
    return PyObject_Repr(v);
  if (PyIndex_Check(v)) {
    PyObject *i = PyNumber_Index(v);
    if (i == NULL)
      return NULL;
    PyObject *s = PyObject_Str(i);
    Py_DECREF(i);
    return s;
  }
  PyErr_Format(PyExc_TypeError,
               "%s() argument '%s' must be str, int, float or bool, not %.100s",
               fn, keyword, Py_TYPE(v)->tp_name);
  return NULL;
}

/* drumca_config_set(cfg, setting, text of v); -1 with an exception set. */
static int set_one(drumca_config *cfg, const char *fn, const char *keyword,
                   const char *setting, PyObject *v) {
  PyObject *text =
      value_text(fn, keyword, v, strcmp(setting, "snapshot-at") == 0);
  if (text == NULL)
    return -1;
  Py_ssize_t len;
  const char *s = PyUnicode_AsUTF8AndSize(text, &len);
  if (s == NULL) {
    Py_DECREF(text);
    return -1;
  }
  if ((size_t)len != strlen(s)) {
    Py_DECREF(text);
    PyErr_Format(PyExc_ValueError, "%s: the value holds a NUL character",
                 setting);
    return -1;
  }
  drumca_error err = {{0}};
  const drumca_status st = drumca_config_set(cfg, setting, s, &err);
  Py_DECREF(text);
  if (st != DRUMCA_OK) {
    raise_status(st, &err);
    return -1;
  }
  return 0;
}

/* Fills cfg from the keywords of fn() (None: not given), run()'s too when
 * `run`; -1 with an exception. */
static int config_from_kwargs(drumca_config *cfg, PyObject *kwargs,
                              const char *fn, bool run) {
  if (kwargs == NULL)
    return 0;
  /* Unknown keywords first, whatever their values. */
  PyObject *key, *value;
  Py_ssize_t pos = 0;
  while (PyDict_Next(kwargs, &pos, &key, &value)) {
    const char *k = PyUnicode_Check(key) ? PyUnicode_AsUTF8(key) : NULL;
    if (k == NULL) {
      PyErr_Clear();
      PyErr_Format(PyExc_TypeError, "%s() keywords must be strings", fn);
      return -1;
    }
    if (setting_of(k, run) == NULL) {
      PyErr_Format(PyExc_TypeError,
                   "%s() got an unexpected keyword argument '%s'%s", fn, k,
                   strcmp(k, "lambda") == 0 ? " (use lambda_)" : "");
      return -1;
    }
  }
  PyObject *h0 = PyDict_GetItemString(kwargs, "h0");
  PyObject *fill = PyDict_GetItemString(kwargs, "fill");
  if (h0 != NULL && h0 != Py_None && fill != NULL && fill != Py_None) {
    PyErr_SetString(PyExc_ValueError, "give h0 or fill, not both");
    return -1;
  }
  /* In table order: the preset first, as `drumca run` does, so that the
   * single settings adjust the reading it sets. */
  const drumca_setting_info *s;
  for (size_t i = 0; (s = drumca_config_setting(i)) != NULL; i++) {
    char kw[64];
    keyword_of(s, kw, sizeof kw);
    PyObject *v = takes(s, run) ? PyDict_GetItemString(kwargs, kw) : NULL;
    if (v == NULL || v == Py_None)
      continue;
    if (set_one(cfg, fn, kw, s->name, v) < 0)
      return -1;
  }
  return 0;
}

static void Sim_release(SimObject *self) {
  drumca_observer_free(self->obs);
  self->obs = NULL;
  drumca_sim_free(self->sim);
  self->sim = NULL;
}

static int Sim_init(SimObject *self, PyObject *args, PyObject *kwargs) {
  if (PyTuple_GET_SIZE(args) != 0) {
    PyErr_SetString(PyExc_TypeError, "Sim() takes keyword arguments only");
    return -1;
  }
  if (self->sim != NULL) {
    /* A view of the old lattice may be alive: it must stay valid. */
    PyErr_SetString(PyExc_RuntimeError, "Sim is already initialised");
    return -1;
  }
  drumca_config cfg;
  drumca_config_init(&cfg);
  cfg.threads = 1; /* the module's default; 0 = one per processor */
  int rc = config_from_kwargs(&cfg, kwargs, "Sim", false);
  drumca_error err = {{0}};
  drumca_status st = DRUMCA_OK;
  if (rc == 0) {
    st = drumca_config_validate(&cfg, &err);
    if (st != DRUMCA_OK) {
      raise_status(st, &err);
      rc = -1;
    }
  }
  drumca_sim *sim = NULL;
  drumca_observer *obs = NULL;
  if (rc == 0) {
    /* As drumca run: libgomp, unable to create a thread, would end the
     * interpreter from inside the first step (threads.c). */
    st = drumca_threads_check(cfg.sectors, cfg.threads, &err);
    if (cfg.threads == 0)
      cfg.threads = omp_get_num_procs();
    if (st == DRUMCA_OK)
      st = drumca_sim_new(&cfg.model, &sim, &err);
    if (st == DRUMCA_OK)
      st = drumca_sim_set_engine(sim, cfg.engine, &err);
    if (st == DRUMCA_OK && cfg.sectors > 0)
      st = drumca_sim_set_sectors(sim, cfg.sectors, cfg.threads, &err);
    if (st == DRUMCA_OK)
      st = drumca_observer_new(cfg.model.nx, cfg.model.ny, &obs, &err);
    if (st != DRUMCA_OK) {
      drumca_sim_free(sim);
      raise_status(st, &err);
      rc = -1;
    }
  }
  drumca_config_free(&cfg);
  if (rc < 0)
    return -1;
  self->sim = sim;
  self->obs = obs;
  self->accepted_at_last_observe = 0;
  return 0;
}

static void Sim_dealloc(SimObject *self) {
  Sim_release(self);
  Py_TYPE(self)->tp_free((PyObject *)self);
}

/* The sim, or NULL with an exception when there is none or it is busy. */
static drumca_sim *usable(SimObject *self) {
  if (self->sim == NULL) {
    PyErr_SetString(PyExc_RuntimeError, "Sim is not initialised");
    return NULL;
  }
  if (self->busy) {
    PyErr_SetString(PyExc_RuntimeError, "Sim is busy in another thread");
    return NULL;
  }
  return self->sim;
}

static PyObject *Sim_step(SimObject *self, PyObject *args, PyObject *kwargs) {
  static char *kwlist[] = {"n", NULL};
  long n = 1;
  if (!PyArg_ParseTupleAndKeywords(args, kwargs, "|l:step", kwlist, &n))
    return NULL;
  if (n < 0) {
    PyErr_SetString(PyExc_ValueError, "step: n must be >= 0");
    return NULL;
  }
  drumca_sim *sim = usable(self);
  if (sim == NULL)
    return NULL;
  self->busy = true;
  for (long i = 0; i < n; i++) {
    drumca_error err = {{0}};
    drumca_status st;
    Py_BEGIN_ALLOW_THREADS st = drumca_sim_step(sim, &err);
    Py_END_ALLOW_THREADS if (st != DRUMCA_OK) {
      self->busy = false;
      raise_status(st, &err);
      return NULL;
    }
    if (PyErr_CheckSignals() < 0) {
      self->busy = false;
      return NULL;
    }
  }
  self->busy = false;
  Py_RETURN_NONE;
}

static PyObject *Sim_observe(SimObject *self, PyObject *Py_UNUSED(ignored)) {
  drumca_sim *sim = usable(self);
  if (sim == NULL)
    return NULL;
  drumca_sample s;
  drumca_observe(self->obs, drumca_sim_lattice(sim), &s);
  s.t = drumca_sim_t(sim);
  s.accepted = drumca_sim_accepted(sim) - self->accepted_at_last_observe;
  self->accepted_at_last_observe = drumca_sim_accepted(sim);
  return Py_BuildValue(
      "{s:l,s:K,s:d,s:d,s:d,s:d,s:i,s:d,s:d,s:i}", "t", s.t, "accepted",
      (unsigned long long)s.accepted, "surface_b_fraction",
      s.surface_b_fraction, "radial_index", s.radial_index, "axial_index",
      s.axial_index, "k_star", s.k_star, "n_bands", s.n_bands, "mean_h_high",
      s.mean_h_high, "mean_h_low", s.mean_h_low, "h_max", s.h_max);
}

static PyObject *Sim_rho_y(SimObject *self, PyObject *Py_UNUSED(ignored)) {
  drumca_sim *sim = usable(self);
  if (sim == NULL)
    return NULL;
  const int ny = drumca_sim_lattice(sim)->ny;
  npy_intp dims[1] = {ny};
  PyObject *arr = PyArray_SimpleNew(1, dims, NPY_FLOAT32);
  if (arr == NULL)
    return NULL;
  double *rho = drumca_observer_rho_buffer(self->obs);
  drumca_rho_y(drumca_sim_lattice(sim), rho);
  float *out = PyArray_DATA((PyArrayObject *)arr);
  for (int y = 0; y < ny; y++)
    out[y] = (float)rho[y];
  return arr;
}

/* A read-only view of lattice memory whose base is self. */
static PyObject *lattice_view(SimObject *self, int nd, npy_intp *dims, int type,
                              void *data) {
  PyObject *arr =
      PyArray_New(&PyArray_Type, nd, dims, type, NULL, data, 0, 0, NULL);
  if (arr == NULL)
    return NULL;
  PyArray_CLEARFLAGS((PyArrayObject *)arr, NPY_ARRAY_WRITEABLE);
  Py_INCREF(self);
  if (PyArray_SetBaseObject((PyArrayObject *)arr, (PyObject *)self) < 0) {
    Py_DECREF(arr); /* SetBaseObject took the reference even on failure */
    return NULL;
  }
  return arr;
}

static PyObject *Sim_get_sigma(SimObject *self, void *Py_UNUSED(closure)) {
  if (self->sim == NULL) {
    PyErr_SetString(PyExc_RuntimeError, "Sim is not initialised");
    return NULL;
  }
  const drumca_lattice *lat = drumca_sim_lattice(self->sim);
  npy_intp dims[3] = {lat->nx, lat->ny, lat->nz};
  return lattice_view(self, 3, dims, NPY_UINT8, lat->sigma);
}

static PyObject *Sim_get_heights(SimObject *self, void *Py_UNUSED(closure)) {
  if (self->sim == NULL) {
    PyErr_SetString(PyExc_RuntimeError, "Sim is not initialised");
    return NULL;
  }
  const drumca_lattice *lat = drumca_sim_lattice(self->sim);
  npy_intp dims[2] = {lat->nx, lat->ny};
  return lattice_view(self, 2, dims, NPY_INT32, lat->h);
}

static PyObject *Sim_get_t(SimObject *self, void *Py_UNUSED(closure)) {
  if (self->sim == NULL) {
    PyErr_SetString(PyExc_RuntimeError, "Sim is not initialised");
    return NULL;
  }
  return PyLong_FromLong(drumca_sim_t(self->sim));
}

static PyObject *Sim_get_accepted(SimObject *self, void *Py_UNUSED(closure)) {
  if (self->sim == NULL) {
    PyErr_SetString(PyExc_RuntimeError, "Sim is not initialised");
    return NULL;
  }
  return PyLong_FromUnsignedLongLong(drumca_sim_accepted(self->sim));
}

static PyObject *Sim_get_attempts(SimObject *self, void *Py_UNUSED(closure)) {
  if (self->sim == NULL) {
    PyErr_SetString(PyExc_RuntimeError, "Sim is not initialised");
    return NULL;
  }
  return PyLong_FromUnsignedLongLong(drumca_sim_attempts(self->sim));
}

static PyMethodDef Sim_methods[] = {
    {"step", (PyCFunction)(void (*)(void))Sim_step,
     METH_VARARGS | METH_KEYWORDS,
     "step(n=1)\n--\n\nRuns n time steps (the GIL released during each). "
     "Raises drumca.OverflowError when a rotation would overflow nz, and "
     "KeyboardInterrupt after the current step on Ctrl-C."},
    {"observe", (PyCFunction)Sim_observe, METH_NOARGS,
     "observe()\n--\n\nThe columns of a timeseries.csv row for the current "
     "state, as a dict; accepted counts the slides since the previous "
     "observe() (or since step 0)."},
    {"rho_y", (PyCFunction)Sim_rho_y, METH_NOARGS,
     "rho_y()\n--\n\nrho(y), the B fraction of each slice, as a new float32 "
     "array (ny,)."},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef Sim_getset[] = {
    {"sigma", (getter)Sim_get_sigma, NULL,
     "The lattice, a read-only uint8 view (nx, ny, nz) of the simulation's "
     "memory (0 empty, 1 A, 2 B); it keeps the Sim alive.",
     NULL},
    {"heights", (getter)Sim_get_heights, NULL,
     "The column heights, a read-only int32 view (nx, ny).", NULL},
    {"t", (getter)Sim_get_t, NULL, "Completed time steps.", NULL},
    {"accepted", (getter)Sim_get_accepted, NULL,
     "Slides accepted since step 0.", NULL},
    {"attempts", (getter)Sim_get_attempts, NULL,
     "Slide attempts made since step 0.", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

static PyTypeObject SimType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "drumca.Sim",
    .tp_basicsize = sizeof(SimObject),
    .tp_itemsize = 0,
    .tp_dealloc = (destructor)Sim_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "Sim(*, nx=10, ny=200, nz=40, h0=None, fill=None, faa=0.4, "
              "fab=0.44, fbb=1.0, r=30, lambda_=0.5, seed=1, end_wall='B', "
              "x_wall='empty', floor='empty', slide_unit='sweep', "
              "relax_cap=1000, friction_side=..., self_term=True, "
              "engine='fast', sectors=0, "
              "threads=1, preset=None)\n--\n\n"
              "A rotating-drum simulation set up as `drumca run` sets it up. "
              "Keywords are the run flags with '_' for '-' (lambda_ for "
              "--lambda); None or an omitted keyword keeps the default. "
              "ValueError carries the library's message.",
    .tp_methods = Sim_methods,
    .tp_getset = Sim_getset,
    .tp_init = (initproc)Sim_init,
    .tp_new = PyType_GenericNew,
};

/* drumca.load(run_dir) and drumca.load_snapshot(run_dir, t): the outputs of
 * a `drumca run` directory (README.md, "Outputs"), read back with numpy.load
 * and json.loads called through the C API; the CSV files are parsed here.
 * A missing directory or required file raises OSError (from errno, naming
 * the path); a file that cannot be parsed raises ValueError naming it. */

/* os.path.join(dir, name) as a str; NULL with an exception on failure. */
static PyObject *run_file(PyObject *dir, const char *name) {
  PyObject *ospath = PyImport_ImportModule("os.path");
  if (ospath == NULL)
    return NULL;
  PyObject *p = PyObject_CallMethod(ospath, "join", "Os", dir, name);
  Py_DECREF(ospath);
  return p;
}

/* stat(path): 1 when it exists, 0 when it does not (ENOENT), -1 with
 * OSError otherwise. */
static int path_stat(PyObject *path, struct stat *st) {
  PyObject *b = PyUnicode_EncodeFSDefault(path);
  if (b == NULL)
    return -1;
  int rc = stat(PyBytes_AS_STRING(b), st);
  int err = errno;
  Py_DECREF(b);
  if (rc == 0)
    return 1;
  if (err == ENOENT)
    return 0;
  errno = err;
  PyErr_SetFromErrnoWithFilenameObject(PyExc_OSError, path);
  return -1;
}

/* The regular file `path` opened for reading as the library opens every
 * file it reads (drumca_open_regular: a FIFO or a device is refused at
 * once, never waited on); the caller fcloses it. NULL with OSError: from
 * errno naming the path when it cannot be opened, the library's line when
 * it is not a regular file. */
static FILE *open_file(PyObject *path) {
  PyObject *b = PyUnicode_EncodeFSDefault(path);
  if (b == NULL)
    return NULL;
  FILE *f = NULL;
  drumca_error err;
  const drumca_status st =
      drumca_open_regular(PyBytes_AS_STRING(b), NULL, &f, &err);
  Py_DECREF(b);
  if (st == DRUMCA_EIO)
    PyErr_SetFromErrnoWithFilenameObject(PyExc_OSError, path);
  else if (st != DRUMCA_OK)
    PyErr_SetString(PyExc_OSError, err.msg);
  return f;
}

/* The whole file as a malloc'd NUL-terminated buffer (*len bytes before the
 * NUL); NULL with OSError or MemoryError. */
static char *read_whole(PyObject *path, size_t *len) {
  FILE *f = open_file(path);
  if (f == NULL)
    return NULL;
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap);
  for (;;) {
    if (buf == NULL) {
      fclose(f);
      PyErr_NoMemory();
      return NULL;
    }
    n += fread(buf + n, 1, cap - n - 1, f);
    if (n < cap - 1)
      break;
    char *nb = realloc(buf, cap * 2);
    if (nb == NULL)
      free(buf);
    buf = nb;
    cap *= 2;
  }
  if (ferror(f)) {
    int err = errno;
    fclose(f);
    free(buf);
    errno = err != 0 ? err : EIO;
    PyErr_SetFromErrnoWithFilenameObject(PyExc_OSError, path);
    return NULL;
  }
  fclose(f);
  buf[n] = '\0';
  *len = n;
  return buf;
}

/* Replaces the pending exception with ValueError("<path>: <what> (<the
 * original message>)"), one line, the original as __cause__. */
static void malformed(PyObject *path, const char *what) {
  PyObject *type, *value, *tb;
  PyErr_Fetch(&type, &value, &tb);
  PyErr_NormalizeException(&type, &value, &tb);
  PyObject *msg = value != NULL ? PyObject_Str(value) : NULL;
  if (msg == NULL)
    PyErr_Clear();
  PyObject *line = NULL;
  if (msg != NULL) {
    PyObject *nl = PyUnicode_FromString("\n"), *sp = PyUnicode_FromString(" ");
    if (nl != NULL && sp != NULL)
      line = PyUnicode_Replace(msg, nl, sp, -1);
    Py_XDECREF(nl);
    Py_XDECREF(sp);
    if (line == NULL)
      PyErr_Clear();
  }
  Py_XDECREF(msg);
  if (line != NULL)
    PyErr_Format(PyExc_ValueError, "%U: %s (%U)", path, what, line);
  else
    PyErr_Format(PyExc_ValueError, "%U: %s", path, what);
  Py_XDECREF(line);
  if (value != NULL) {
    PyObject *t2, *v2, *tb2;
    PyErr_Fetch(&t2, &v2, &tb2);
    PyErr_NormalizeException(&t2, &v2, &tb2);
    PyException_SetCause(v2, value); /* steals value */
    PyErr_Restore(t2, v2, tb2);
  }
  Py_XDECREF(type);
  Py_XDECREF(tb);
}

/* numpy.load(path, allow_pickle=False), which must give an ndarray: a
 * missing file is OSError, anything numpy cannot read is ValueError.
 * numpy reads the file open_file opened (its own open would wait on a
 * FIFO). */
static PyObject *load_npy(PyObject *path) {
  FILE *f = open_file(path);
  if (f == NULL)
    return NULL;
  const int fd = fcntl(fileno(f), F_DUPFD_CLOEXEC, 0);
  fclose(f);
  if (fd < 0) {
    PyErr_SetFromErrnoWithFilenameObject(PyExc_OSError, path);
    return NULL;
  }
  PyObject *file = PyFile_FromFd(fd, NULL, "rb", -1, NULL, NULL, NULL, 1);
  if (file == NULL) {
    close(fd);
    return NULL;
  }
  PyObject *np = PyImport_ImportModule("numpy");
  PyObject *load = np != NULL ? PyObject_GetAttrString(np, "load") : NULL;
  Py_XDECREF(np);
  PyObject *args = PyTuple_Pack(1, file);
  PyObject *kw = Py_BuildValue("{s:O}", "allow_pickle", Py_False);
  PyObject *a = NULL;
  if (load != NULL && args != NULL && kw != NULL)
    a = PyObject_Call(load, args, kw);
  Py_XDECREF(args);
  Py_XDECREF(kw);
  Py_XDECREF(load);
  /* Closed whatever numpy did; close() must not run with numpy's exception
   * pending, and a read-only file's close loses nothing when it fails. */
  PyObject *type, *value, *tb;
  PyErr_Fetch(&type, &value, &tb);
  Py_XDECREF(PyObject_CallMethod(file, "close", NULL));
  Py_DECREF(file);
  PyErr_Clear();
  PyErr_Restore(type, value, tb);
  if (a == NULL) {
    if (PyErr_ExceptionMatches(PyExc_MemoryError) ||
        PyErr_ExceptionMatches(PyExc_KeyboardInterrupt))
      return NULL;
    malformed(path, "not a valid .npy file");
    return NULL;
  }
  if (!PyArray_Check(a)) {
    Py_DECREF(a);
    PyErr_Format(PyExc_ValueError, "%U: not a valid .npy file (not an array)",
                 path);
    return NULL;
  }
  return a;
}

/* run.json parsed by json.loads; it must hold a JSON object. */
static PyObject *load_json(PyObject *path) {
  size_t len;
  char *buf = read_whole(path, &len);
  if (buf == NULL)
    return NULL;
  PyObject *json = PyImport_ImportModule("json");
  if (json == NULL) {
    free(buf);
    return NULL;
  }
  PyObject *r = PyObject_CallMethod(json, "loads", "y#", buf, (Py_ssize_t)len);
  free(buf);
  Py_DECREF(json);
  if (r == NULL) {
    if (PyErr_ExceptionMatches(PyExc_ValueError) ||
        PyErr_ExceptionMatches(PyExc_RecursionError))
      malformed(path, "malformed JSON");
    return NULL;
  }
  if (!PyDict_Check(r)) {
    Py_DECREF(r);
    PyErr_Format(PyExc_ValueError, "%U: malformed JSON (not an object)", path);
    return NULL;
  }
  return r;
}

/* The field [s, e) of a CSV line, with blanks and '\r' trimmed, made a
 * NUL-terminated string in place. */
static char *trim_field(char *s, char *e) {
  while (s < e && (*s == ' ' || *s == '\t'))
    s++;
  while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r'))
    e--;
  *e = '\0';
  return s;
}

/* Splits `line` (NUL-terminated, modified) at commas into at most `max`
 * trimmed fields; returns their count, or max + 1 when there are more. */
static size_t split_csv(char *line, char **fields, size_t max) {
  size_t n = 0;
  char *s = line;
  for (;;) {
    char *c = strchr(s, ',');
    char *e = c != NULL ? c : s + strlen(s);
    if (n == max)
      return max + 1;
    fields[n++] = trim_field(s, e);
    if (c == NULL)
      return n;
    s = c + 1;
  }
}

/* A CSV file whose header names its columns and whose rows are numbers, as
 * a dict name -> float64 array (length 0 when only the header is there). */
static PyObject *load_csv(PyObject *path) {
  enum { MAX_COLS = 64 };
  size_t len;
  char *buf = read_whole(path, &len);
  if (buf == NULL)
    return NULL;
  PyObject *result = NULL;
  double *vals = NULL;
  size_t nrows = 0, cap = 0, ncols = 0;
  char *fields[MAX_COLS + 1];
  char *names[MAX_COLS];
  if (strlen(buf) != len) {
    PyErr_Format(PyExc_ValueError, "%U: malformed CSV (a NUL byte)", path);
    goto done;
  }
  char *line = buf;
  size_t lineno = 0;
  while (line != NULL && *line != '\0') {
    char *nl = strchr(line, '\n');
    if (nl != NULL)
      *nl = '\0';
    char *next = nl != NULL ? nl + 1 : NULL;
    lineno++;
    if (lineno == 1) {
      ncols = split_csv(line, names, MAX_COLS);
      if (ncols > MAX_COLS) {
        PyErr_Format(PyExc_ValueError,
                     "%U: malformed CSV (more than %d columns)", path,
                     MAX_COLS);
        goto done;
      }
      for (size_t i = 0; i < ncols; i++) {
        if (names[i][0] == '\0') {
          PyErr_Format(PyExc_ValueError,
                       "%U: malformed CSV (an empty column name in the "
                       "header)",
                       path);
          goto done;
        }
        for (size_t j = 0; j < i; j++)
          if (strcmp(names[i], names[j]) == 0) {
            PyErr_Format(PyExc_ValueError,
                         "%U: malformed CSV (column '%s' twice)", path,
                         names[i]);
            goto done;
          }
      }
    } else if (trim_field(line, line + strlen(line))[0] != '\0') {
      size_t n = split_csv(line, fields, ncols);
      if (n != ncols) {
        PyErr_Format(PyExc_ValueError,
                     "%U: line %zu: malformed CSV (%s fields, the header "
                     "has %zu)",
                     path, lineno, n > ncols ? "more" : "fewer", ncols);
        goto done;
      }
      if (nrows == cap) {
        size_t ncap = cap == 0 ? 64 : cap * 2;
        double *nv = realloc(vals, ncap * ncols * sizeof *vals);
        if (nv == NULL) {
          PyErr_NoMemory();
          goto done;
        }
        vals = nv;
        cap = ncap;
      }
      for (size_t i = 0; i < ncols; i++) {
        char *end;
        double v = PyOS_string_to_double(fields[i], &end, NULL);
        if (PyErr_Occurred() || fields[i][0] == '\0' || *end != '\0') {
          PyErr_Clear();
          PyErr_Format(PyExc_ValueError,
                       "%U: line %zu: malformed CSV ('%s' in column %s is "
                       "not a number)",
                       path, lineno, fields[i], names[i]);
          goto done;
        }
        vals[nrows * ncols + i] = v;
      }
      nrows++;
    }
    line = next;
  }
  if (lineno == 0) {
    PyErr_Format(PyExc_ValueError, "%U: malformed CSV (no header)", path);
    goto done;
  }
  result = PyDict_New();
  if (result == NULL)
    goto done;
  for (size_t i = 0; i < ncols; i++) {
    npy_intp dim = (npy_intp)nrows;
    PyObject *a = PyArray_SimpleNew(1, &dim, NPY_FLOAT64);
    if (a == NULL) {
      Py_CLEAR(result);
      goto done;
    }
    double *d = PyArray_DATA((PyArrayObject *)a);
    for (size_t r = 0; r < nrows; r++)
      d[r] = vals[r * ncols + i];
    int rc = PyDict_SetItemString(result, names[i], a);
    Py_DECREF(a);
    if (rc < 0) {
      Py_CLEAR(result);
      goto done;
    }
  }
done:
  free(vals);
  free(buf);
  return result;
}

/* The run directory argument: a str path (os.fspath), which must be a
 * directory with run.json (OSError otherwise). New reference. */
static PyObject *run_dir_arg(PyObject *arg) {
  PyObject *dir = PyOS_FSPath(arg);
  if (dir == NULL)
    return NULL;
  if (PyBytes_Check(dir)) {
    PyObject *s = PyUnicode_DecodeFSDefaultAndSize(PyBytes_AS_STRING(dir),
                                                   PyBytes_GET_SIZE(dir));
    Py_DECREF(dir);
    dir = s;
    if (dir == NULL)
      return NULL;
  }
  struct stat st;
  int e = path_stat(dir, &st);
  if (e <= 0 || !S_ISDIR(st.st_mode)) {
    if (e >= 0) {
      errno = e == 0 ? ENOENT : ENOTDIR;
      PyErr_SetFromErrnoWithFilenameObject(PyExc_OSError, dir);
    }
    Py_DECREF(dir);
    return NULL;
  }
  return dir;
}

typedef struct {
  unsigned long long t;
  PyObject *path;
} snapshot_entry;

static int snapshot_cmp(const void *a, const void *b) {
  unsigned long long x = ((const snapshot_entry *)a)->t;
  unsigned long long y = ((const snapshot_entry *)b)->t;
  return (x > y) - (x < y);
}

/* "sigma_<t>.npy" with t decimal digits (no sign, no leading zero but
 * "0"): 1 and *t, else 0. */
static int snapshot_name(const char *name, unsigned long long *t) {
  size_t n = strlen(name);
  if (n < 11 || strncmp(name, "sigma_", 6) != 0 ||
      strcmp(name + n - 4, ".npy") != 0)
    return 0;
  const char *d = name + 6;
  size_t nd = n - 10;
  if (nd > 19 || (nd > 1 && d[0] == '0'))
    return 0;
  unsigned long long v = 0;
  for (size_t i = 0; i < nd; i++) {
    if (d[i] < '0' || d[i] > '9')
      return 0;
    v = v * 10 + (unsigned long long)(d[i] - '0');
  }
  *t = v;
  return 1;
}

/* {t: path of sigma_<t>.npy} for every snapshot in dir, in order of t. */
static PyObject *list_snapshots(PyObject *dir) {
  PyObject *b = PyUnicode_EncodeFSDefault(dir);
  if (b == NULL)
    return NULL;
  DIR *d = opendir(PyBytes_AS_STRING(b));
  Py_DECREF(b);
  if (d == NULL) {
    PyErr_SetFromErrnoWithFilenameObject(PyExc_OSError, dir);
    return NULL;
  }
  snapshot_entry *es = NULL;
  size_t n = 0, cap = 0;
  PyObject *result = NULL;
  struct dirent *de;
  errno = 0;
  while ((de = readdir(d)) != NULL) {
    unsigned long long t;
    if (!snapshot_name(de->d_name, &t))
      continue;
    if (n == cap) {
      size_t ncap = cap == 0 ? 16 : cap * 2;
      snapshot_entry *ne = realloc(es, ncap * sizeof *es);
      if (ne == NULL) {
        PyErr_NoMemory();
        goto done;
      }
      es = ne;
      cap = ncap;
    }
    es[n].t = t;
    es[n].path = run_file(dir, de->d_name);
    if (es[n].path == NULL)
      goto done;
    n++;
    errno = 0;
  }
  if (errno != 0) {
    PyErr_SetFromErrnoWithFilenameObject(PyExc_OSError, dir);
    goto done;
  }
  if (n > 0)
    qsort(es, n, sizeof *es, snapshot_cmp);
  result = PyDict_New();
  if (result == NULL)
    goto done;
  for (size_t i = 0; i < n; i++) {
    PyObject *k = PyLong_FromUnsignedLongLong(es[i].t);
    int rc = k != NULL ? PyDict_SetItem(result, k, es[i].path) : -1;
    Py_XDECREF(k);
    if (rc < 0) {
      Py_CLEAR(result);
      goto done;
    }
  }
done:
  closedir(d);
  for (size_t i = 0; i < n; i++)
    Py_DECREF(es[i].path);
  free(es);
  return result;
}

/* result[key] = loader(dir/name); when `optional`, a missing file is left
 * out. 0, or -1 with an exception. */
static int load_into(PyObject *result, const char *key, PyObject *dir,
                     const char *name, PyObject *(*loader)(PyObject *),
                     bool optional) {
  PyObject *path = run_file(dir, name);
  if (path == NULL)
    return -1;
  if (optional) {
    struct stat st;
    int e = path_stat(path, &st);
    if (e <= 0) {
      Py_DECREF(path);
      return e;
    }
  }
  PyObject *v = loader(path);
  Py_DECREF(path);
  if (v == NULL)
    return -1;
  int rc = PyDict_SetItemString(result, key, v);
  Py_DECREF(v);
  return rc;
}

static PyObject *drumca_load(PyObject *Py_UNUSED(mod), PyObject *arg) {
  PyObject *dir = run_dir_arg(arg);
  if (dir == NULL)
    return NULL;
  PyObject *result = PyDict_New();
  if (result == NULL)
    goto fail;
  if (load_into(result, "run", dir, "run.json", load_json, false) < 0 ||
      load_into(result, "timeseries", dir, "timeseries.csv", load_csv, false) <
          0 ||
      load_into(result, "rho_y", dir, "rho_y.npy", load_npy, false) < 0 ||
      load_into(result, "profile_h", dir, "profile_h.csv", load_csv, false) < 0)
    goto fail;
  static const char *const optional[] = {"rho_xy", "h_xy", "grad_h", "flux_a",
                                         "flux_b"};
  for (size_t i = 0; i < sizeof optional / sizeof optional[0]; i++) {
    char name[32];
    snprintf(name, sizeof name, "%s.npy", optional[i]);
    if (load_into(result, optional[i], dir, name, load_npy, true) < 0)
      goto fail;
  }
  PyObject *snaps = list_snapshots(dir);
  if (snaps == NULL)
    goto fail;
  int rc = PyDict_SetItemString(result, "snapshots", snaps);
  Py_DECREF(snaps);
  if (rc < 0)
    goto fail;
  Py_DECREF(dir);
  return result;
fail:
  Py_XDECREF(result);
  Py_DECREF(dir);
  return NULL;
}

static PyObject *drumca_load_snapshot(PyObject *Py_UNUSED(mod),
                                      PyObject *args) {
  PyObject *arg, *targ;
  if (!PyArg_ParseTuple(args, "OO:load_snapshot", &arg, &targ))
    return NULL;
  if (PyBool_Check(targ) || !PyIndex_Check(targ)) {
    PyErr_SetString(PyExc_TypeError, "load_snapshot: t must be an int");
    return NULL;
  }
  PyObject *tv = PyNumber_Index(targ);
  if (tv == NULL)
    return NULL;
  unsigned long long t = PyLong_AsUnsignedLongLong(tv);
  Py_DECREF(tv);
  if (PyErr_Occurred()) {
    PyErr_Clear();
    PyErr_SetString(PyExc_ValueError,
                    "load_snapshot: t must be a step >= 0 (below 2**64)");
    return NULL;
  }
  PyObject *dir = run_dir_arg(arg);
  if (dir == NULL)
    return NULL;
  char name[48];
  snprintf(name, sizeof name, "sigma_%llu.npy", t);
  PyObject *path = run_file(dir, name);
  Py_DECREF(dir);
  if (path == NULL)
    return NULL;
  PyObject *a = load_npy(path);
  Py_DECREF(path);
  return a;
}

/* ---------------------------------------------------------------- run -- */

/* The run's stop hook, called between steps without the GIL: takes it to
 * let Python's signal handlers run; a KeyboardInterrupt (or any exception
 * they raise) stays set and stops the run as SIGINT does `drumca run`. */
static int run_stop(void *ctx) {
  (void)ctx;
  PyGILState_STATE g = PyGILState_Ensure();
  const int stop = PyErr_Occurred() != NULL || PyErr_CheckSignals() < 0;
  PyGILState_Release(g);
  return stop ? SIGINT : 0;
}

static PyObject *drumca_run_py(PyObject *Py_UNUSED(mod), PyObject *args,
                               PyObject *kwargs) {
  PyObject *out_bytes = NULL;
  if (!PyArg_ParseTuple(args, "O&:run", PyUnicode_FSConverter, &out_bytes))
    return NULL;
  drumca_config cfg;
  drumca_config_init(&cfg);
  int rc = config_from_kwargs(&cfg, kwargs, "run", true);
  const char *out = PyBytes_AS_STRING(out_bytes);
  if (rc == 0 && (strlen(out) == 0 || strlen(out) >= sizeof cfg.out_dir)) {
    PyErr_SetString(PyExc_ValueError, "run: out must be a directory's path");
    rc = -1;
  }
  if (rc == 0)
    snprintf(cfg.out_dir, sizeof cfg.out_dir, "%s", out);
  Py_DECREF(out_bytes);
  drumca_error err = {{0}};
  drumca_run *run = NULL;
  drumca_status st = DRUMCA_OK;
  if (rc == 0) {
    st = drumca_config_validate(&cfg, &err);
    if (st == DRUMCA_OK)
      st = drumca_run_open(&cfg, &run, &err);
  }
  drumca_config_free(&cfg);
  if (rc < 0)
    return NULL;
  if (st != DRUMCA_OK) {
    raise_status(st, &err);
    return NULL;
  }
  const drumca_run_hooks hooks = {run_stop, NULL, NULL};
  Py_BEGIN_ALLOW_THREADS st =
      drumca_run_step(run, drumca_run_steps(run), &hooks, &err);
  drumca_error fin_err = {{0}};
  st = drumca_run_finish(run, st, &err, &fin_err);
  err = fin_err;
  Py_END_ALLOW_THREADS const drumca_run_outcome outcome =
      drumca_run_outcome_of(run);
  drumca_run_free(run);
  if (PyErr_Occurred())
    return NULL; /* the KeyboardInterrupt that stopped it, checkpoint written */
  if (st != DRUMCA_OK) {
    raise_status(st, &err);
    return NULL;
  }
  return PyUnicode_FromString(outcome == DRUMCA_RUN_COMPLETED ? "completed"
                                                              : "interrupted");
}

static PyMethodDef drumca_functions[] = {
    {"run", (PyCFunction)(void (*)(void))drumca_run_py,
     METH_VARARGS | METH_KEYWORDS,
     "run(out, **params)\n--\n\nRuns as `drumca run --out out` with the "
     "same settings (keywords as for Sim, plus steps, sample_every, "
     "snapshot_at (a list of steps), average_from, checkpoint_every, force) "
     "and writes the same files, byte for byte. Returns 'completed', or "
     "raises: ValueError for a bad setting or a directory that is not "
     "empty or in use, OSError for a file that cannot be written, "
     "drumca.OverflowError; KeyboardInterrupt after the current step, with "
     "a checkpoint written (`drumca resume out` continues)."},
    {"load", (PyCFunction)drumca_load, METH_O,
     "load(run_dir)\n--\n\nThe outputs of a `drumca run` directory as a dict: "
     "'run' (run.json as a dict), 'timeseries' (column -> float64 array), "
     "'rho_y' (numpy.load of rho_y.npy), 'profile_h' (x, h_mean arrays), "
     "each of 'rho_xy', 'h_xy', 'grad_h', 'flux_a', 'flux_b' whose .npy "
     "exists, and 'snapshots' ({t: path of sigma_<t>.npy}, not read; see "
     "load_snapshot). OSError for a missing directory or file, ValueError "
     "for a malformed one."},
    {"load_snapshot", (PyCFunction)drumca_load_snapshot, METH_VARARGS,
     "load_snapshot(run_dir, t)\n--\n\nnumpy.load of run_dir/sigma_<t>.npy "
     "(uint8 (nx, ny, nz)). OSError when it is missing, ValueError when it "
     "is malformed."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef drumca_module = {
    PyModuleDef_HEAD_INIT,
    "drumca",
    "drumca: the Yanagita rotating-drum segregation automaton (libdrumca).",
    -1,
    drumca_functions,
    NULL,
    NULL,
    NULL,
    NULL};

PyMODINIT_FUNC PyInit_drumca(void);

PyMODINIT_FUNC PyInit_drumca(void) {
  import_array();
  if (PyType_Ready(&SimType) < 0)
    return NULL;
  PyObject *m = PyModule_Create(&drumca_module);
  if (m == NULL)
    return NULL;
  drumca_overflow_error = PyErr_NewExceptionWithDoc(
      "drumca.OverflowError",
      "A rotation would push a column past nz (the library's "
      "DRUMCA_EOVERFLOW); not the builtin OverflowError.",
      PyExc_RuntimeError, NULL);
  if (drumca_overflow_error == NULL) {
    Py_DECREF(m);
    return NULL;
  }
  Py_INCREF(drumca_overflow_error);
  if (PyModule_AddObject(m, "OverflowError", drumca_overflow_error) < 0) {
    Py_DECREF(drumca_overflow_error);
    Py_DECREF(m);
    return NULL;
  }
  Py_INCREF(&SimType);
  if (PyModule_AddObject(m, "Sim", (PyObject *)&SimType) < 0) {
    Py_DECREF(&SimType);
    Py_DECREF(m);
    return NULL;
  }
  return m;
}
