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
 * Each node is a point and a split: point i splits its cell on joint split[i]; a point below the split
 * goes left, any other right. Cells are closed intervals, so either side may hold a point on the
 * split. Insertion keeps the KD-tree a scapegoat tree (alpha = 0.7): when a new node lands deeper than
 * log(n) / log(1 / alpha) + 2, the lowest ancestor whose one side holds more than alpha of it is rebuilt
 * balanced (median splits). Every path stays O(log n), whatever the order of insertion (a tree growing
 * down a corridor inserts nearly sorted), and insertion is amortised O(log^2 n).
 *
 * Continuous joints are wrapped into [-pi, pi) as they are read (points and queries), so any finite
 * angle is answered as its wrapped twin; the scan wraps the same way before it is asked.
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
    int32_t *size;      /* nodes in each node's subtree (itself included) */
    int32_t root;
    double lo[MAX_DIM], hi[MAX_DIM];  /* the points' range per joint: the root cell */
    Py_ssize_t rebuilds;
    int busy;           /* inside sync: a row's __float__ calling back into this tree is refused */
} Tree;

#define ALPHA 0.7
#define MAX_PATH 256    /* deeper than any scapegoat tree of 2**31 nodes (~62 levels) */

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
        double a = fabs(q - lo), b = fabs(q - hi);  /* at most 2 pi: points and queries are wrapped */
        if (a > TWO_PI) a = fmod(a, TWO_PI);
        if (b > TWO_PI) b = fmod(b, TWO_PI);
        if (a > PI) a = TWO_PI - a;
        if (b > PI) b = TWO_PI - b;
        return a < b ? a : b;
    }
    if (q < lo) return lo - q;
    if (q > hi) return q - hi;
    return 0.0;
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
    double old_lo = s->lo[k], old_hi = s->hi[k], old_gap = s->gaps[k];
    double gl = gap(t, k, old_lo, v, s->q[k]);  /* left: [lo, v] */
    double gr = gap(t, k, v, old_hi, s->q[k]);  /* right: [v, hi] */
    int left_first = gl <= gr;
    for (int side = 0; side < 2; side++) {
        int left = side == 0 ? left_first : !left_first;
        int32_t child = left ? t->left[node] : t->right[node];
        if (child < 0) continue;
        s->gaps[k] = left ? gl : gr;
        double b = bound_of(t, s->gaps);  /* summed afresh: a running sum would drift with long bounded joints */
        if (b > s->best + s->margin + 1e-12 * fabs(b)) continue;
        if (left) s->hi[k] = v; else s->lo[k] = v;
        visit(s, child);
        s->lo[k] = old_lo; s->hi[k] = old_hi;
    }
    s->gaps[k] = old_gap;
}

static int32_t nearest_of(const Tree *t, const double *q) {
    Search s;
    s.t = t; s.q = q;
    s.best = INFINITY; s.best_i = -1;
    for (int k = 0; k < t->dim; k++) {
        s.lo[k] = t->lo[k]; s.hi[k] = t->hi[k];
        s.gaps[k] = gap(t, k, t->lo[k], t->hi[k], q[k]);
    }
    /* with 1e-12 of the bound itself, far above the few ulps by which a bound and a key can round apart */
    s.margin = 1e-9 * (1.0 + t->dim * PI * (t->l1 ? 1.0 : t->dim * PI));
    if (t->root >= 0) visit(&s, t->root);
    return s.best_i;
}

/* --- insertion: a scapegoat KD-tree -------------------------------------------------------------- */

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
    int32_t *z = PyMem_Realloc(t->size, (size_t)cap * sizeof(int32_t));
    if (!z) return -1;
    t->size = z;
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

/* The deepest level a node may be inserted at before a subtree is rebuilt: log(n) / log(1 / alpha) + 2. */
static int depth_limit(Py_ssize_t n) { return (int)(log((double)n + 1.0) / log(1.0 / ALPHA)) + 2; }

/* Median split of idx[0..m) on joint k (quickselect): idx[want] is the median, smaller ones before it. */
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

/* A balanced subtree of idx[0..m), splitting on joint depth % dim; its root. Recursion: log2(m) deep. */
static int32_t build(Tree *t, int32_t *idx, Py_ssize_t m, int depth) {
    if (m <= 0) return -1;
    int k = depth % t->dim;
    Py_ssize_t mid = m / 2;
    select_k(t, idx, m, mid, k);
    int32_t node = idx[mid];
    t->split[node] = (unsigned char)k;
    t->size[node] = (int32_t)m;
    /* closed cells: points equal to the split may sit on either side, the search allows for it */
    t->left[node] = build(t, idx, mid, depth + 1);
    t->right[node] = build(t, idx + mid + 1, m - mid - 1, depth + 1);
    return node;
}

/* Rebuild the subtree under node (at the given depth) balanced; its new root. */
static int rebuild_subtree(Tree *t, int32_t node, int depth, int32_t *out) {
    Py_ssize_t m = t->size[node];
    int32_t *idx = PyMem_Malloc((size_t)m * sizeof(int32_t));
    if (!idx) return -1;
    Py_ssize_t head = 0, tail = 0;
    idx[tail++] = node;
    while (head < tail) {  /* the subtree's nodes, breadth first, in the buffer that then holds them */
        int32_t v = idx[head++];
        if (t->left[v] >= 0) idx[tail++] = t->left[v];
        if (t->right[v] >= 0) idx[tail++] = t->right[v];
    }
    *out = build(t, idx, m, depth);
    PyMem_Free(idx);
    t->rebuilds++;
    return 0;
}

static int rebuild_all(Tree *t) {
    if (t->n == 0) return 0;
    int32_t *idx = PyMem_Malloc((size_t)t->n * sizeof(int32_t));
    if (!idx) return -1;
    for (Py_ssize_t i = 0; i < t->n; i++) idx[i] = (int32_t)i;
    t->root = build(t, idx, t->n, 0);
    PyMem_Free(idx);
    t->rebuilds++;
    return 0;
}

static void widen(Tree *t, Py_ssize_t i) {
    const double *p = t->x + i * t->dim;
    for (int k = 0; k < t->dim; k++) {
        if (i == 0 || p[k] < t->lo[k]) t->lo[k] = p[k];
        if (i == 0 || p[k] > t->hi[k]) t->hi[k] = p[k];
    }
}

/* Insert point i (t->n is i + 1): down to a leaf, then a scapegoat rebuild if it landed too deep. */
static int insert(Tree *t, Py_ssize_t i) {
    const double *p = t->x + i * t->dim;
    t->left[i] = t->right[i] = -1;
    t->size[i] = 1;
    widen(t, i);
    if (t->root < 0) { t->root = (int32_t)i; t->split[i] = 0; return 0; }
    int32_t path[MAX_PATH];
    int len = 0;
    int32_t node = t->root;
    for (;;) {
        path[len++] = node;
        t->size[node]++;
        int k = t->split[node];
        int32_t *side = p[k] < t->x[(Py_ssize_t)node * t->dim + k] ? &t->left[node] : &t->right[node];
        if (*side < 0) {
            *side = (int32_t)i;
            t->split[i] = (unsigned char)((k + 1) % t->dim);
            break;
        }
        node = *side;
        if (len == MAX_PATH) return -2;  /* cannot happen: rebuilds keep every path under depth_limit */
    }
    if (len + 1 <= depth_limit(t->n)) return 0;
    /* the lowest ancestor one of whose sides holds more than alpha of it (one exists: the path is too long) */
    int32_t child = (int32_t)i;
    for (int j = len - 1; j >= 0; j--) {
        int32_t a = path[j];
        if (t->size[child] > ALPHA * t->size[a]) {
            int32_t top;
            if (rebuild_subtree(t, a, j, &top) < 0) return -1;
            if (j == 0) t->root = top;
            else if (t->left[path[j - 1]] == a) t->left[path[j - 1]] = top;
            else t->right[path[j - 1]] = top;
            return 0;
        }
        child = a;
    }
    return rebuild_all(t);  /* not reached for a consistent tree; rebuilding everything is always right */
}

static int height_of(const Tree *t, int32_t node) {
    if (node < 0) return 0;
    int l = height_of(t, t->left[node]), r = height_of(t, t->right[node]);
    return 1 + (l > r ? l : r);
}

/* --- Python type ------------------------------------------------------------------------------ */

static int ready(const Tree *t) {
    if (t->dim == 0) {
        PyErr_SetString(PyExc_TypeError, "KDTree.__init__ was not called");
        return 0;
    }
    if (t->busy) {
        PyErr_SetString(PyExc_RuntimeError, "KDTree used from inside its own sync (a row's __float__)");
        return 0;
    }
    return 1;
}

/* A point's joints as doubles, continuous ones wrapped into [-pi, pi). Each item is fetched again after
 * the previous one's conversion, which may run Python code (a __float__) that changes the sequence. */
static int read_point(const Tree *t, PyObject *obj, double *out) {
    PyObject *seq = PySequence_Fast(obj, "a point must be a sequence of floats");
    if (!seq) return -1;
    for (int k = 0; k <= t->dim; k++) {  /* the length checked again after each conversion, and at the end */
        if (PySequence_Fast_GET_SIZE(seq) != t->dim) {
            PyErr_Format(PyExc_ValueError, "a point must have %d joints, got %zd", t->dim,
                         PySequence_Fast_GET_SIZE(seq));
            Py_DECREF(seq);
            return -1;
        }
        if (k == t->dim) break;
        PyObject *v = PySequence_Fast_GET_ITEM(seq, k);
        Py_INCREF(v);
        double d = PyFloat_CheckExact(v) ? PyFloat_AS_DOUBLE(v) : PyFloat_AsDouble(v);
        Py_DECREF(v);
        if (d == -1.0 && PyErr_Occurred()) { Py_DECREF(seq); return -1; }
        if (!isfinite(d)) {
            PyErr_SetString(PyExc_ValueError, "a point's joints must be finite");
            Py_DECREF(seq);
            return -1;
        }
        if (t->mode != MODE_NONE && t->cont[k] && (d > PI || d < -PI)) d = py_mod(d + PI, TWO_PI) - PI;
        out[k] = d;
    }
    Py_DECREF(seq);
    return 0;
}

static int Tree_init(Tree *self, PyObject *args, PyObject *kwds) {
    static char *kwlist[] = {"continuous", "l1", NULL};
    PyObject *cont, *l1;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "OO", kwlist, &cont, &l1)) return -1;
    if (self->dim) {
        PyErr_SetString(PyExc_TypeError, "a KDTree is made once");
        return -1;
    }
    if (!PyBool_Check(l1)) {
        PyErr_SetString(PyExc_TypeError, "l1 must be True or False");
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
    unsigned char kinds[MAX_DIM];
    for (Py_ssize_t k = 0; k < dim; k++) {
        PyObject *v = PySequence_Fast_GET_ITEM(seq, k);
        if (!PyBool_Check(v)) {
            PyErr_SetString(PyExc_TypeError, "continuous must be booleans (True or False), one per joint");
            Py_DECREF(seq);
            return -1;
        }
        kinds[k] = (unsigned char)(v == Py_True);
        all &= kinds[k]; any |= kinds[k];
    }
    Py_DECREF(seq);
    if (self->dim) {  /* made meanwhile, by the sequence's own code calling __init__ (review 64) */
        PyErr_SetString(PyExc_TypeError, "a KDTree is made once");
        return -1;
    }
    memcpy(self->cont, kinds, (size_t)dim);
    self->l1 = l1 == Py_True;
    self->mode = all ? MODE_ALL : any ? MODE_MIXED : MODE_NONE;
    self->n = 0;
    self->root = -1;
    self->ndead = 0;
    self->dim = (int)dim;  /* last: a tree is ready once dim is set */
    return 0;
}

static void Tree_dealloc(Tree *self) {
    PyMem_Free(self->x); PyMem_Free(self->left); PyMem_Free(self->right); PyMem_Free(self->size);
    PyMem_Free(self->split); PyMem_Free(self->dead);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static PyObject *Tree_sync(Tree *self, PyObject *args) {
    PyObject *rows;
    Py_ssize_t n;
    if (!PyArg_ParseTuple(args, "O!n", &PyList_Type, &rows, &n)) return NULL;
    if (!ready(self)) return NULL;
    if (n < 0 || n > PyList_GET_SIZE(rows) || n > INT32_MAX) {
        PyErr_Format(PyExc_ValueError, "n must be 0 to len(rows) (%zd), got %zd", PyList_GET_SIZE(rows), n);
        return NULL;
    }
    if (n <= self->n) Py_RETURN_NONE;
    Py_ssize_t first = self->n;
    PyObject *snap = PyList_GetSlice(rows, first, n);  /* the rows held: a __float__ cannot pull them away */
    if (!snap) return NULL;
    if (grow(self, n) < 0) { Py_DECREF(snap); return PyErr_NoMemory(); }
    /* many rows at once (a first sync, or one that doubles the tree): read them all, then build once */
    int bulk = n - first >= first && n - first > 1;
    self->busy = 1;
    for (Py_ssize_t i = first; i < n; i++) {
        if (read_point(self, PyList_GET_ITEM(snap, i - first), self->x + i * self->dim) < 0) {
            self->busy = 0;
            Py_DECREF(snap);
            if (bulk) self->n = first;  /* nothing of this sync is in the tree */
            return NULL;
        }
        if (self->dead) self->dead[i] = 0;
        if (!bulk) {
            self->n = i + 1;
            int rc = insert(self, i);
            if (rc < 0) {
                self->busy = 0;
                Py_DECREF(snap);
                if (rc == -2) {
                    PyErr_SetString(PyExc_RuntimeError, "KDTree: a path past its bound (a bug: please report it)");
                    return NULL;
                }
                return PyErr_NoMemory();
            }
        }
    }
    self->busy = 0;
    Py_DECREF(snap);
    if (bulk) {
        for (Py_ssize_t i = first; i < n; i++) widen(self, i);
        self->n = n;
        if (rebuild_all(self) < 0) { self->n = first; return PyErr_NoMemory(); }
    }
    Py_RETURN_NONE;
}

static PyObject *Tree_nearest(Tree *self, PyObject *q) {
    double p[MAX_DIM];
    if (!ready(self)) return NULL;
    if (read_point(self, q, p) < 0) return NULL;
    return PyLong_FromLong((long)nearest_of(self, p));
}

static PyObject *Tree_kill(Tree *self, PyObject *arg) {
    if (!ready(self)) return NULL;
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

static PyObject *Tree_get_depth(Tree *self, void *Py_UNUSED(closure)) {
    return PyLong_FromLong(self->dim ? height_of(self, self->root) : 0);
}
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
    {"depth", (getter)Tree_get_depth, NULL, "the KD-tree's height (its longest path, in nodes)", NULL},
    {"rebuilds", (getter)Tree_get_rebuilds, NULL, "balanced rebuilds so far (subtrees and whole)", NULL},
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
