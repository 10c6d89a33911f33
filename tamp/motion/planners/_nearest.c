/* Exact nearest neighbour on the joint space: an incremental KD-tree whose continuous joints wrap.
 *
 * Why compiled: past a few thousand nodes a tree's nearest-neighbour query was most of an RRT
 * iteration (59 % on the narrow scene, benchmarks/motion.py --free-nn), and no numpy or scipy
 * structure answers one query, amid insertions, in under ~15 us from Python. This one answers in
 * about a microsecond; tamp/motion/planners/neighbours.py falls back to the numpy scan and scipy's
 * KD-tree when it is not built (setup.py builds it optionally).
 *
 * The answer is the scan's: the same per-joint arithmetic as Neighbours.keys and
 * Neighbours._torus_l1_scores, summed joint by joint, and ties go to the lowest index. A cell is
 * skipped only when a lower bound on its distance exceeds the best by a margin far above rounding.
 *
 * Each node is a point and a split: point i splits its cell on joint dim[i]; a point below the split
 * goes left, any other right. Cells are closed intervals, so either side may hold a point on the
 * split. Inserted in a tree's order, the KD-tree is rebuilt balanced (median splits) when a path grows
 * past 3 log2(n) + 8, which bounds the search's recursion.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#define MAX_DIM 64
#define MODE_ALL 0   /* every joint continuous: pi - ||d| - pi|, as Neighbours.keys */
#define MODE_MIXED 1 /* some continuous: |(d + pi) mod 2 pi - pi| for those, |d| for the rest */
#define MODE_NONE 2  /* every joint bounded: |d| */

static const double PI = 3.14159265358979311600;  /* math.pi */
static const double TWO_PI = 6.28318530717958623200;  /* 2.0 * math.pi */

typedef struct {
    PyObject_HEAD
    int dim;
    int l1;
    int mode;
    unsigned char cont[MAX_DIM];
    Py_ssize_t n, cap;
    double *x;          /* n x dim */
    int32_t *left, *right;
    unsigned char *split;
    unsigned char *dead;
    Py_ssize_t ndead;
    int32_t root;
    int max_depth;      /* deepest insertion path since the last (re)build */
    double lo[MAX_DIM], hi[MAX_DIM];  /* the points' range per joint: the root cell */
    Py_ssize_t rebuilds;
} Tree;

/* --- per-joint arithmetic: the scan's ------------------------------------------------------- */

/* numpy's float remainder (sign of the divisor), as (d + pi) % (2 pi) in Neighbours.keys */
static inline double py_mod(double a, double b) {
    double m = fmod(a, b);
    if (m != 0.0) {
        if ((b < 0) != (m < 0)) m += b;
    } else {
        m = copysign(0.0, b);
    }
    return m;
}

/* The joint's term: for MODE_ALL under L1 the scan's score term ||d| - pi| (larger is nearer), else
 * the wrapped absolute difference. */
static inline double term(const Tree *t, int k, double c, double q) {
    double d = c - q;
    if (t->mode == MODE_ALL) {
        double a = fabs(fabs(d) - PI);
        return t->l1 ? a : PI - a;
    }
    if (t->mode == MODE_MIXED && t->cont[k]) return fabs(py_mod(d + PI, TWO_PI) - PI);
    return fabs(d);
}

/* key of point i: smaller is nearer (for MODE_ALL under L1 the negated score, so ties stay ties) */
static inline double key_of(const Tree *t, const double *p, const double *q) {
    double s = 0.0;
    if (t->mode == MODE_ALL && t->l1) {
        for (int k = 0; k < t->dim; k++) s += term(t, k, p[k], q[k]);
        return -s;
    }
    if (t->l1) {
        for (int k = 0; k < t->dim; k++) s += term(t, k, p[k], q[k]);
    } else {
        for (int k = 0; k < t->dim; k++) { double w = term(t, k, p[k], q[k]); s += w * w; }
    }
    return s;
}

/* The least wrapped distance from q to a point of [lo, hi] on joint k (0 inside). */
static inline double gap(const Tree *t, int k, double lo, double hi, double q) {
    if (lo > hi) return 0.0;  /* an empty side: no bound needed, the cell holds nothing of it */
    if (t->mode != MODE_NONE && t->cont[k]) {
        if (hi - lo >= TWO_PI) return 0.0;
        if ((q >= lo && q <= hi) || (q + TWO_PI >= lo && q + TWO_PI <= hi) || (q - TWO_PI >= lo && q - TWO_PI <= hi))
            return 0.0;
        double a = fabs(q - lo), b = fabs(q - hi);
        while (a > TWO_PI) a -= TWO_PI;  /* rare: joints are wrapped, so these are below 4 pi */
        while (b > TWO_PI) b -= TWO_PI;
        if (a > PI) a = TWO_PI - a;
        if (b > PI) b = TWO_PI - b;
        return a < b ? a : b;
    }
    if (q < lo) return lo - q;
    if (q > hi) return q - hi;
    return 0.0;
}

/* A joint's gap's share of the bound (the bound is the sum of the shares). */
static inline double share(const Tree *t, double g) {
    if (t->mode == MODE_ALL && t->l1) return g - PI;
    return t->l1 ? g : g * g;
}

/* A lower bound on any key in the cell, from its per-joint gaps. */
static inline double bound_of(const Tree *t, const double *gaps) {
    double s = 0.0;
    if (t->mode == MODE_ALL && t->l1) {
        for (int k = 0; k < t->dim; k++) s += PI - gaps[k];
        return -s;
    }
    if (t->l1) {
        for (int k = 0; k < t->dim; k++) s += gaps[k];
    } else {
        for (int k = 0; k < t->dim; k++) s += gaps[k] * gaps[k];
    }
    return s;
}

/* --- search ----------------------------------------------------------------------------------- */

typedef struct {
    const Tree *t;
    const double *q;
    double lo[MAX_DIM], hi[MAX_DIM], gaps[MAX_DIM];
    double bound;  /* bound_of(gaps), kept as a running sum (its rounding is far inside the margin) */
    double best;
    int32_t best_i;
    double margin;
} Search;

static inline int beats(double key, int32_t i, double best, int32_t best_i) {
    return key < best || (key == best && (best_i < 0 || i < best_i));
}

/* Visit a node's point, then its sides, the one with the smaller gap first; a side is skipped when its bound
 * is past the best. s->lo, s->hi and s->gaps are the node's cell, and are as they were on return. */
static void visit(Search *s, int32_t node) {
    const Tree *t = s->t;
    const double *p = t->x + (Py_ssize_t)node * t->dim;
    if (!t->dead || !t->dead[node]) {
        double key = key_of(t, p, s->q);
        if (beats(key, node, s->best, s->best_i)) { s->best = key; s->best_i = node; }
    }
    int k = t->split[node];
    double v = p[k];
    double old_lo = s->lo[k], old_hi = s->hi[k], old_gap = s->gaps[k], old_bound = s->bound;
    double gl = gap(t, k, old_lo, v, s->q[k]);  /* left: [lo, v] */
    double gr = gap(t, k, v, old_hi, s->q[k]);  /* right: [v, hi] */
    int left_first = gl <= gr;
    for (int side = 0; side < 2; side++) {
        int left = side == 0 ? left_first : !left_first;
        int32_t child = left ? t->left[node] : t->right[node];
        if (child < 0) continue;
        double g = left ? gl : gr;
        double b = old_bound - share(t, old_gap) + share(t, g);
        if (b > s->best + s->margin) continue;
        s->gaps[k] = g;
        s->bound = b;
        if (left) s->hi[k] = v; else s->lo[k] = v;
        visit(s, child);
        s->lo[k] = old_lo; s->hi[k] = old_hi;
    }
    s->gaps[k] = old_gap;
    s->bound = old_bound;
}

static int32_t nearest_of(const Tree *t, const double *q) {
    Search s;
    s.t = t; s.q = q;
    s.best = INFINITY; s.best_i = -1;
    for (int k = 0; k < t->dim; k++) {
        s.lo[k] = t->lo[k]; s.hi[k] = t->hi[k];
        s.gaps[k] = gap(t, k, t->lo[k], t->hi[k], q[k]);
    }
    /* far above the few ulps by which a bound and a key can round apart */
    s.bound = bound_of(t, s.gaps);
    s.margin = 1e-9 * (1.0 + t->dim * PI * (t->l1 ? 1.0 : t->dim * PI));
    if (t->root >= 0) visit(&s, t->root);
    return s.best_i;
}

/* --- insertion and balanced rebuild ------------------------------------------------------------ */

static int grow(Tree *t, Py_ssize_t need) {
    if (need <= t->cap) return 0;
    Py_ssize_t cap = t->cap ? t->cap : 256;
    while (cap < need) cap *= 2;
    double *x = PyMem_Realloc(t->x, (size_t)cap * t->dim * sizeof(double));
    if (!x) return -1;
    t->x = x;
    int32_t *l = PyMem_Realloc(t->left, (size_t)cap * sizeof(int32_t));
    if (!l) return -1;
    t->left = l;
    int32_t *r = PyMem_Realloc(t->right, (size_t)cap * sizeof(int32_t));
    if (!r) return -1;
    t->right = r;
    unsigned char *sp = PyMem_Realloc(t->split, (size_t)cap);
    if (!sp) return -1;
    t->split = sp;
    if (t->dead) {
        unsigned char *dd = PyMem_Realloc(t->dead, (size_t)cap);
        if (!dd) return -1;
        memset(dd + t->cap, 0, (size_t)(cap - t->cap));
        t->dead = dd;
    }
    t->cap = cap;
    return 0;
}

static int log2_ceil(Py_ssize_t n) { int d = 0; while (((Py_ssize_t)1 << d) < n) d++; return d; }

/* Median split of idx[0..m) on joint k (quickselect), the median's index first returned. */
static void select_k(const Tree *t, int32_t *idx, Py_ssize_t m, Py_ssize_t want, int k) {
    Py_ssize_t lo = 0, hi = m - 1;
    while (lo < hi) {
        double pivot = t->x[(Py_ssize_t)idx[(lo + hi) / 2] * t->dim + k];
        Py_ssize_t i = lo, j = hi;
        while (i <= j) {
            while (t->x[(Py_ssize_t)idx[i] * t->dim + k] < pivot) i++;
            while (t->x[(Py_ssize_t)idx[j] * t->dim + k] > pivot) j--;
            if (i <= j) { int32_t tmp = idx[i]; idx[i] = idx[j]; idx[j] = tmp; i++; j--; }
        }
        if (want <= j) hi = j;
        else if (want >= i) lo = i;
        else return;
    }
}

static int32_t build(Tree *t, int32_t *idx, Py_ssize_t m, int depth) {
    if (m <= 0) return -1;
    int k = depth % t->dim;
    Py_ssize_t mid = m / 2;
    select_k(t, idx, m, mid, k);
    int32_t node = idx[mid];
    t->split[node] = (unsigned char)k;
    if (depth + 1 > t->max_depth) t->max_depth = depth + 1;
    /* closed cells: points equal to the split may sit on either side, the search allows for it */
    t->left[node] = build(t, idx, mid, depth + 1);
    t->right[node] = build(t, idx + mid + 1, m - mid - 1, depth + 1);
    return node;
}

static int rebuild(Tree *t) {
    int32_t *idx = PyMem_Malloc((size_t)(t->n ? t->n : 1) * sizeof(int32_t));
    if (!idx) return -1;
    for (Py_ssize_t i = 0; i < t->n; i++) idx[i] = (int32_t)i;
    t->max_depth = 0;
    t->root = build(t, idx, t->n, 0);
    PyMem_Free(idx);
    t->rebuilds++;
    return 0;
}

static void insert(Tree *t, Py_ssize_t i) {
    const double *p = t->x + i * t->dim;
    t->left[i] = t->right[i] = -1;
    for (int k = 0; k < t->dim; k++) {
        if (i == 0 || p[k] < t->lo[k]) t->lo[k] = p[k];
        if (i == 0 || p[k] > t->hi[k]) t->hi[k] = p[k];
    }
    if (t->root < 0) { t->root = (int32_t)i; t->split[i] = 0; t->max_depth = 1; return; }
    int32_t node = t->root;
    int depth = 1;
    for (;;) {
        int k = t->split[node];
        int32_t *side = p[k] < t->x[(Py_ssize_t)node * t->dim + k] ? &t->left[node] : &t->right[node];
        depth++;
        if (*side < 0) {
            *side = (int32_t)i;
            t->split[i] = (unsigned char)((k + 1) % t->dim);
            break;
        }
        node = *side;
    }
    if (depth > t->max_depth) t->max_depth = depth;
}

/* --- Python type ------------------------------------------------------------------------------ */

static int read_point(const Tree *t, PyObject *obj, double *out) {
    PyObject *seq = PySequence_Fast(obj, "a point must be a sequence of floats");
    if (!seq) return -1;
    if (PySequence_Fast_GET_SIZE(seq) != t->dim) {
        PyErr_Format(PyExc_ValueError, "a point must have %d joints, got %zd", t->dim, PySequence_Fast_GET_SIZE(seq));
        Py_DECREF(seq);
        return -1;
    }
    PyObject **items = PySequence_Fast_ITEMS(seq);
    for (int k = 0; k < t->dim; k++) {
        PyObject *v = items[k];
        double d = PyFloat_CheckExact(v) ? PyFloat_AS_DOUBLE(v) : PyFloat_AsDouble(v);
        if (d == -1.0 && PyErr_Occurred()) { Py_DECREF(seq); return -1; }
        if (!isfinite(d)) {
            PyErr_SetString(PyExc_ValueError, "a point's joints must be finite");
            Py_DECREF(seq);
            return -1;
        }
        out[k] = d;
    }
    Py_DECREF(seq);
    return 0;
}

static int Tree_init(Tree *self, PyObject *args, PyObject *kwds) {
    static char *kwlist[] = {"continuous", "l1", NULL};
    PyObject *cont;
    int l1;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "Op", kwlist, &cont, &l1)) return -1;
    if (self->dim) {
        PyErr_SetString(PyExc_TypeError, "a KDTree is made once");
        return -1;
    }
    PyObject *seq = PySequence_Fast(cont, "continuous must be a sequence of booleans, one per joint");
    if (!seq) return -1;
    Py_ssize_t dim = PySequence_Fast_GET_SIZE(seq);
    if (dim < 1 || dim > MAX_DIM) {
        PyErr_Format(PyExc_ValueError, "1 to %d joints, got %zd", MAX_DIM, dim);
        Py_DECREF(seq);
        return -1;
    }
    int all = 1, any = 0;
    for (Py_ssize_t k = 0; k < dim; k++) {
        int c = PyObject_IsTrue(PySequence_Fast_GET_ITEM(seq, k));
        if (c < 0) { Py_DECREF(seq); return -1; }
        self->cont[k] = (unsigned char)c;
        all &= c; any |= c;
    }
    Py_DECREF(seq);
    self->dim = (int)dim;
    self->l1 = l1;
    self->mode = all ? MODE_ALL : any ? MODE_MIXED : MODE_NONE;
    self->n = 0;
    self->root = -1;
    self->max_depth = 0;
    self->ndead = 0;
    return 0;
}

static void Tree_dealloc(Tree *self) {
    PyMem_Free(self->x); PyMem_Free(self->left); PyMem_Free(self->right);
    PyMem_Free(self->split); PyMem_Free(self->dead);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static PyObject *Tree_sync(Tree *self, PyObject *args) {
    PyObject *rows;
    Py_ssize_t n;
    if (!PyArg_ParseTuple(args, "O!n", &PyList_Type, &rows, &n)) return NULL;
    if (n > PyList_GET_SIZE(rows) || n > INT32_MAX) {
        PyErr_SetString(PyExc_ValueError, "n is past the rows given");
        return NULL;
    }
    if (n <= self->n) Py_RETURN_NONE;
    if (grow(self, n) < 0) return PyErr_NoMemory();
    for (Py_ssize_t i = self->n; i < n; i++) {
        if (read_point(self, PyList_GET_ITEM(rows, i), self->x + i * self->dim) < 0) return NULL;
        if (self->dead) self->dead[i] = 0;
        insert(self, i);
        self->n = i + 1;
    }
    if (self->max_depth > 3 * log2_ceil(self->n + 1) + 8 && rebuild(self) < 0) return PyErr_NoMemory();
    Py_RETURN_NONE;
}

static PyObject *Tree_nearest(Tree *self, PyObject *q) {
    double p[MAX_DIM];
    if (read_point(self, q, p) < 0) return NULL;
    return PyLong_FromLong((long)nearest_of(self, p));
}

static PyObject *Tree_kill(Tree *self, PyObject *arg) {
    Py_ssize_t i = PyNumber_AsSsize_t(arg, PyExc_IndexError);
    if (i == -1 && PyErr_Occurred()) return NULL;
    if (i < 0 || i >= self->n) { PyErr_SetString(PyExc_IndexError, "no such node"); return NULL; }
    if (!self->dead) {
        self->dead = PyMem_Calloc((size_t)self->cap, 1);
        if (!self->dead) return PyErr_NoMemory();
    }
    if (!self->dead[i]) { self->dead[i] = 1; self->ndead++; }
    Py_RETURN_NONE;
}

static Py_ssize_t Tree_len(Tree *self) { return self->n; }

static PyObject *Tree_get_depth(Tree *self, void *Py_UNUSED(closure)) { return PyLong_FromLong(self->max_depth); }
static PyObject *Tree_get_rebuilds(Tree *self, void *Py_UNUSED(closure)) { return PyLong_FromSsize_t(self->rebuilds); }

static PyMethodDef Tree_methods[] = {
    {"sync", (PyCFunction)Tree_sync, METH_VARARGS,
     "sync(rows, n): insert rows[len(self):n] (lists of floats), the tree's newest nodes."},
    {"nearest", (PyCFunction)Tree_nearest, METH_O,
     "nearest(q): the index of the nearest live node (ties: the lowest index), -1 if none."},
    {"kill", (PyCFunction)Tree_kill, METH_O, "kill(i): node i is never returned again."},
    {NULL, NULL, 0, NULL},
};

static PyGetSetDef Tree_getset[] = {
    {"depth", (getter)Tree_get_depth, NULL, "the deepest path since the last balanced build", NULL},
    {"rebuilds", (getter)Tree_get_rebuilds, NULL, "balanced rebuilds so far", NULL},
    {NULL, NULL, NULL, NULL, NULL},
};

static PySequenceMethods Tree_as_sequence = {.sq_length = (lenfunc)Tree_len};

static PyTypeObject TreeType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "tamp.motion.planners._nearest.KDTree",
    .tp_doc = "KDTree(continuous, l1): exact nearest neighbour on a joint space whose continuous joints wrap.",
    .tp_basicsize = sizeof(Tree),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Tree_init,
    .tp_dealloc = (destructor)Tree_dealloc,
    .tp_methods = Tree_methods,
    .tp_getset = Tree_getset,
    .tp_as_sequence = &Tree_as_sequence,
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_nearest",
    "Exact nearest neighbour for tamp's trees, compiled (see tamp/motion/planners/neighbours.py).", -1,
    NULL, NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__nearest(void) {
    if (PyType_Ready(&TreeType) < 0) return NULL;
    PyObject *m = PyModule_Create(&module);
    if (!m) return NULL;
    Py_INCREF(&TreeType);
    if (PyModule_AddObject(m, "KDTree", (PyObject *)&TreeType) < 0) {
        Py_DECREF(&TreeType);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
