/* Bounding-sphere hierarchy: top-down build, refit, self, cross and sphere
 * queries with explicit stacks, and the brute-force reference. */
#include "stepbench/sphere_tree.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Node radii are widened by this relative margin (and 1e-300 absolute) so
 * that rounding in their computation can never make a node sphere smaller
 * than what it contains: pruning must not lose a pair. */
#define RADIUS_MARGIN 1e-12

static int pair_reserve(sb_pair_list *l, size_t more)
{
    if (l->count + more <= l->capacity)
        return 0;
    size_t cap = l->capacity ? l->capacity : 64;
    while (cap < l->count + more)
        cap *= 2;
    uint32_t *p = realloc(l->pairs, sizeof(uint32_t) * 2 * cap);
    if (!p)
        return -1;
    l->pairs = p;
    l->capacity = cap;
    return 0;
}

static int pair_push(sb_pair_list *l, uint32_t i, uint32_t j)
{
    if (pair_reserve(l, 1) != 0)
        return -1;
    l->pairs[2 * l->count] = i < j ? i : j;
    l->pairs[2 * l->count + 1] = i < j ? j : i;
    l->count++;
    return 0;
}

void sb_pair_list_free(sb_pair_list *l)
{
    free(l->pairs);
    memset(l, 0, sizeof *l);
}

static int compare_pairs(const void *a, const void *b)
{
    const uint32_t *p = a, *q = b;
    if (p[0] != q[0])
        return p[0] < q[0] ? -1 : 1;
    return p[1] < q[1] ? -1 : (p[1] > q[1] ? 1 : 0);
}

void sb_pair_list_sort(sb_pair_list *l)
{
    if (l->count > 1)
        qsort(l->pairs, l->count, 2 * sizeof(uint32_t), compare_pairs);
}

/* The exact test, identical in the tree and the brute force so their
 * answers agree bit for bit: squared distance against squared reach. */
static int overlap(const double *a, double ra, const double *b, double rb, int dim)
{
    double d2 = 0.0;
    for (int k = 0; k < dim; ++k)
        d2 += (a[k] - b[k]) * (a[k] - b[k]);
    const double reach = ra + rb;
    return d2 < reach * reach;
}

int sb_brute_force_pairs(int dim, size_t n, const double *c, const double *r, sb_pair_list *out,
                         sb_tree_stats *stats)
{
    for (size_t i = 0; i < n; ++i)
        for (size_t j = i + 1; j < n; ++j) {
            if (stats)
                stats->primitive_tests++;
            if (overlap(c + i * (size_t)dim, r[i], c + j * (size_t)dim, r[j], dim) &&
                pair_push(out, (uint32_t)i, (uint32_t)j) != 0)
                return -1;
        }
    return 0;
}

/* A box edge moved outwards by a margin that rounding in c +- r and in the
 * exact test's squared distances cannot cross (as RADIUS_MARGIN does for
 * the spheres): a box must never reject a pair the exact test accepts. */
static double widen(double c, double r)
{
    return RADIUS_MARGIN * (fabs(c) + r) + 1e-300;
}

/* Bounding sphere and box of the packed primitives [first, first+count):
 * the sphere centred at their box's centre, radius the farthest surface. */
static void bound_primitives(const sb_sphere_tree *t, uint32_t first, uint32_t count, sb_tree_node *node,
                             double *box)
{
    const int dim = t->dim;
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int k = 0; k < dim; ++k) {
        lo[k] = INFINITY;
        hi[k] = -INFINITY;
    }
    for (uint32_t q = first; q < first + count; ++q) {
        const double *p = t->packed + 4 * (size_t)q;
        for (int k = 0; k < dim; ++k) {
            lo[k] = p[k] - p[3] < lo[k] ? p[k] - p[3] : lo[k];
            hi[k] = p[k] + p[3] > hi[k] ? p[k] + p[3] : hi[k];
        }
    }
    for (int k = 0; k < 3; ++k)
        node->center[k] = k < dim ? 0.5 * (lo[k] + hi[k]) : 0.0;
    double radius = 0.0;
    for (uint32_t q = first; q < first + count; ++q) {
        const double *p = t->packed + 4 * (size_t)q;
        double d2 = 0.0;
        for (int k = 0; k < dim; ++k)
            d2 += (p[k] - node->center[k]) * (p[k] - node->center[k]);
        const double reach = sqrt(d2) + p[3];
        radius = reach > radius ? reach : radius;
    }
    node->radius = radius * (1.0 + RADIUS_MARGIN) + 1e-300;
    for (int k = 0; k < 3; ++k) {
        const double m = k < dim ? widen(0.5 * (fabs(lo[k]) + fabs(hi[k])), 0.5 * (hi[k] - lo[k])) : 0.0;
        box[k] = lo[k] - m;
        box[3 + k] = hi[k] + m;
    }
}

/* The primitives copied into tree order (sb_sphere_tree.packed). */
static void pack_primitives(sb_sphere_tree *t)
{
    const int dim = t->dim;
    for (size_t q = 0; q < t->n; ++q) {
        const uint32_t i = t->order[q];
        double *p = t->packed + 4 * q;
        for (int k = 0; k < 3; ++k)
            p[k] = k < dim ? t->centers[i * (size_t)dim + (size_t)k] : 0.0;
        p[3] = t->radii[i];
    }
}

/* ---- top-down build ------------------------------------------------------
 * The build partitions records that carry each primitive's centre, radius
 * and index (not indices into the caller's arrays), so every pass over a
 * node's range streams through memory: at a million spheres the gathers
 * through an index array were most of the build. */
typedef struct build_record {
    double c[3], r;
    uint32_t index;
} build_record;

/* The box of records [first, first+count) (their spheres). */
static void box_of_records(const build_record *rec, uint32_t first, uint32_t count, int dim, double lo[3],
                           double hi[3])
{
    for (int k = 0; k < 3; ++k) {
        lo[k] = k < dim ? INFINITY : 0.0;
        hi[k] = k < dim ? -INFINITY : 0.0;
    }
    for (uint32_t q = first; q < first + count; ++q)
        for (int k = 0; k < dim; ++k) {
            lo[k] = rec[q].c[k] - rec[q].r < lo[k] ? rec[q].c[k] - rec[q].r : lo[k];
            hi[k] = rec[q].c[k] + rec[q].r > hi[k] ? rec[q].c[k] + rec[q].r : hi[k];
        }
}

static void swap_records(build_record *rec, uint32_t i, uint32_t j)
{
    const build_record s = rec[i];
    rec[i] = rec[j];
    rec[j] = s;
}

/* Quickselect: records [first, first+count) partitioned so the one at
 * first + k is the k-th smallest along the axis. */
static void select_kth(build_record *rec, uint32_t first, uint32_t count, uint32_t k, int axis)
{
    uint32_t lo = first, hi = first + count - 1, target = first + k;
    while (lo < hi) {
        const double pivot = rec[lo + (hi - lo) / 2].c[axis];
        uint32_t i = lo, j = hi;
        while (i <= j) {
            while (rec[i].c[axis] < pivot)
                ++i;
            while (rec[j].c[axis] > pivot)
                --j;
            if (i <= j) {
                swap_records(rec, i, j);
                ++i;
                if (j == 0)
                    break;
                --j;
            }
        }
        if (target <= j)
            hi = j;
        else if (target >= i)
            lo = i;
        else
            break;
    }
}

static double refit_sum(sb_sphere_tree *t, int pack);

/* A node still to split: its range of records and their box. */
typedef struct build_item {
    uint32_t node, first, count;
    double lo[3], hi[3];
} build_item;

int sb_sphere_tree_build(sb_sphere_tree *t, int dim, size_t n, const double *centers, const double *radii)
{
    memset(t, 0, sizeof *t);
    t->dim = dim;
    t->n = n;
    t->centers = centers;
    t->radii = radii;
    if (n == 0)
        return 0;
    const size_t max_nodes = 2 * n; /* a binary tree with <= n leaves */
    t->nodes = malloc(sizeof(sb_tree_node) * max_nodes);
    t->order = malloc(sizeof(uint32_t) * n);
    t->packed = malloc(sizeof(double) * 4 * n);
    t->boxes = malloc(sizeof(double) * 6 * max_nodes);
    build_record *rec = malloc(sizeof(build_record) * n);
    /* depth-first, so the stack holds one pending sibling a level: grown as
     * the depth needs (log2 n for balanced splits, more for lopsided ones) */
    size_t capacity = 64;
    build_item *stack = malloc(sizeof(build_item) * capacity);
    if (!t->nodes || !t->order || !t->packed || !t->boxes || !rec || !stack) {
        free(rec), free(stack);
        sb_sphere_tree_free(t);
        return -1;
    }
    for (size_t i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k)
            rec[i].c[k] = k < dim ? centers[i * (size_t)dim + (size_t)k] : 0.0;
        rec[i].r = radii[i];
        rec[i].index = (uint32_t)i;
    }
    size_t top = 0;
    t->node_count = 1;
    t->root = 0;
    stack[top] = (build_item){0, 0, (uint32_t)n, {0, 0, 0}, {0, 0, 0}};
    box_of_records(rec, 0, (uint32_t)n, dim, stack[top].lo, stack[top].hi);
    ++top;
    while (top > 0) {
        const build_item it = stack[--top];
        sb_tree_node *node = &t->nodes[it.node];
        if (it.count <= SB_TREE_LEAF) {
            node->first = it.first;
            node->count = it.count;
            node->left = node->right = 0;
            continue;
        }
        int axis = 0;
        for (int k = 1; k < dim; ++k)
            if (it.hi[k] - it.lo[k] > it.hi[axis] - it.lo[axis])
                axis = k;
        /* split at the middle of the box along that axis; the children's
         * boxes grow in the same pass, as each record is classified */
        const double mid = 0.5 * (it.lo[axis] + it.hi[axis]);
        build_item right = {0, 0, 0, {0, 0, 0}, {0, 0, 0}}, left = right;
        for (int k = 0; k < dim; ++k)
            left.lo[k] = right.lo[k] = INFINITY, left.hi[k] = right.hi[k] = -INFINITY;
        uint32_t i = it.first, j = it.first + it.count;
        while (i < j) {
            build_item *side;
            if (rec[i].c[axis] < mid) {
                side = &left;
                ++i;
            } else {
                swap_records(rec, i, --j);
                side = &right;
            }
            const build_record *r = &rec[side == &left ? i - 1 : j];
            for (int k = 0; k < dim; ++k) {
                side->lo[k] = r->c[k] - r->r < side->lo[k] ? r->c[k] - r->r : side->lo[k];
                side->hi[k] = r->c[k] + r->r > side->hi[k] ? r->c[k] + r->r : side->hi[k];
            }
        }
        uint32_t left_count = i - it.first;
        const int median = left_count == 0 || left_count == it.count;
        if (median) { /* one side empty: split at the median, and bound both sides anew */
            left_count = it.count / 2;
            select_kth(rec, it.first, it.count, left_count, axis);
        }
        node->count = 0;
        node->left = (uint32_t)t->node_count++;
        node->right = (uint32_t)t->node_count++;
        right.node = node->right, right.first = it.first + left_count, right.count = it.count - left_count;
        left.node = node->left, left.first = it.first, left.count = left_count;
        if (median) {
            box_of_records(rec, right.first, right.count, dim, right.lo, right.hi);
            box_of_records(rec, left.first, left.count, dim, left.lo, left.hi);
        }
        if (top + 2 > capacity) {
            build_item *grown = realloc(stack, sizeof(build_item) * 2 * capacity);
            if (!grown) {
                free(rec), free(stack);
                sb_sphere_tree_free(t);
                return -1;
            }
            stack = grown;
            capacity *= 2;
        }
        stack[top++] = right;
        stack[top++] = left;
    }
    free(stack);
    for (size_t q = 0; q < n; ++q) {
        t->order[q] = rec[q].index;
        memcpy(t->packed + 4 * q, rec[q].c, sizeof(double) * 3); /* in tree order already: no gather */
        t->packed[4 * q + 3] = rec[q].r;
    }
    free(rec);
    /* Internal spheres tight over their children, as refitting makes them:
     * one bottom-up pass, whose radius sum is the measure refits compare
     * against. */
    t->built_radius_sum = 0.0;
    t->built_radius_sum = refit_sum(t, 0);
    return 0;
}

void sb_sphere_tree_free(sb_sphere_tree *t)
{
    free(t->nodes);
    free(t->order);
    free(t->packed);
    free(t->boxes);
    memset(t, 0, sizeof *t);
}

/* The sphere and box of node k from its primitives (leaf) or its children. */
static void refit_node(sb_sphere_tree *t, uint32_t k)
{
    sb_tree_node *node = &t->nodes[k];
    double *box = t->boxes + 6 * (size_t)k;
    if (node->count > 0) {
        bound_primitives(t, node->first, node->count, node, box);
        return;
    }
    const sb_tree_node *a = &t->nodes[node->left], *b = &t->nodes[node->right];
    const double *ba = t->boxes + 6 * (size_t)node->left, *bb = t->boxes + 6 * (size_t)node->right;
    for (int d = 0; d < 3; ++d) {
        const double la = a->center[d] - a->radius, lb = b->center[d] - b->radius;
        const double ha = a->center[d] + a->radius, hb = b->center[d] + b->radius;
        node->center[d] = d < t->dim ? 0.5 * ((la < lb ? la : lb) + (ha > hb ? ha : hb)) : 0.0;
        box[d] = ba[d] < bb[d] ? ba[d] : bb[d]; /* the union holds both children's boxes exactly */
        box[3 + d] = ba[3 + d] > bb[3 + d] ? ba[3 + d] : bb[3 + d];
    }
    double radius = 0.0;
    for (int c = 0; c < 2; ++c) {
        const sb_tree_node *ch = c ? b : a;
        double d2 = 0.0;
        for (int d = 0; d < t->dim; ++d)
            d2 += (ch->center[d] - node->center[d]) * (ch->center[d] - node->center[d]);
        const double reach = sqrt(d2) + ch->radius;
        radius = reach > radius ? reach : radius;
    }
    node->radius = radius * (1.0 + RADIUS_MARGIN) + 1e-300;
}

/* Refits every node, children before parents (an explicit post-order walk,
 * whatever order the strategy left the array in), after packing the
 * primitives anew when `pack` (they may have moved); returns the radius sum. */
static double refit_sum(sb_sphere_tree *t, int pack)
{
    if (t->node_count == 0)
        return 0.0;
    uint32_t *stack = malloc(sizeof(uint32_t) * 2 * (t->node_count + 1));
    if (!stack)
        return INFINITY;
    if (pack)
        pack_primitives(t); /* the primitives may have moved since the last refit */
    double sum = 0.0;
    size_t top = 0;
    stack[top++] = t->root;
    stack[top++] = 0; /* 0: children not yet visited */
    while (top > 0) {
        const uint32_t state = stack[--top], k = stack[--top];
        const sb_tree_node *node = &t->nodes[k];
        if (node->count > 0 || state == 1) {
            refit_node(t, k);
            sum += t->nodes[k].radius;
            continue;
        }
        stack[top++] = k, stack[top++] = 1;
        stack[top++] = node->right, stack[top++] = 0;
        stack[top++] = node->left, stack[top++] = 0;
    }
    free(stack);
    return sum;
}

double sb_sphere_tree_refit(sb_sphere_tree *t)
{
    const double sum = refit_sum(t, 1);
    return t->built_radius_sum > 0.0 ? sum / t->built_radius_sum : 1.0;
}

/* Two nodes may hold an overlapping pair only if their boxes overlap and
 * their spheres do: the boxes first (comparisons only), the spheres after. */
static inline __attribute__((always_inline)) int nodes_overlap(const sb_sphere_tree *ta, uint32_t a, const sb_sphere_tree *tb, uint32_t b, int dim,
                         sb_tree_stats *stats)
{
    if (stats)
        stats->node_tests++;
    const double *ba = ta->boxes + 6 * (size_t)a, *bb = tb->boxes + 6 * (size_t)b;
    for (int k = 0; k < dim; ++k)
        if (!(ba[k] < bb[3 + k] && bb[k] < ba[3 + k]))
            return 0;
    return overlap(ta->nodes[a].center, ta->nodes[a].radius, tb->nodes[b].center, tb->nodes[b].radius, dim);
}

/* A growable stack of node-index pairs. */
typedef struct pair_stack {
    uint32_t *items;
    size_t top, capacity;
} pair_stack;

static int push2(pair_stack *s, uint32_t a, uint32_t b)
{
    if (s->top + 2 > s->capacity) {
        const size_t cap = s->capacity ? 2 * s->capacity : 256;
        uint32_t *p = realloc(s->items, sizeof(uint32_t) * cap);
        if (!p)
            return -1;
        s->items = p;
        s->capacity = cap;
    }
    s->items[s->top++] = a;
    s->items[s->top++] = b;
    return 0;
}

/* Exact tests between two leaves. same_node: a leaf with itself (only
 * q > p); self_tree: indices of one set, stored as (min, max); otherwise
 * cross pairs keep (index in a, index in b). */
static int leaf_pairs(const sb_sphere_tree *ta, const sb_tree_node *a, const sb_sphere_tree *tb,
                      const sb_tree_node *b, int same_node, int self_tree, sb_pair_list *out, sb_tree_stats *stats)
{
    const int dim = ta->dim;
    for (uint32_t p = 0; p < a->count; ++p) {
        const double *pa = ta->packed + 4 * (size_t)(a->first + p);
        for (uint32_t q = same_node ? p + 1 : 0; q < b->count; ++q) {
            const double *pb = tb->packed + 4 * (size_t)(b->first + q);
            if (stats)
                stats->primitive_tests++;
            if (!overlap(pa, pa[3], pb, pb[3], dim))
                continue;
            const uint32_t i = ta->order[a->first + p], j = tb->order[b->first + q];
            if (self_tree) {
                if (pair_push(out, i, j) != 0)
                    return -1;
            } else {
                if (pair_reserve(out, 1) != 0)
                    return -1;
                out->pairs[2 * out->count] = i;
                out->pairs[2 * out->count + 1] = j;
                out->count++;
            }
        }
    }
    return 0;
}

/* The lecture's traversal: a node with itself descends into (l, l),
 * (r, r) and (l, r); two different nodes that overlap descend the larger.
 * Pairs of different nodes are tested before they are pushed, so the stack
 * only ever holds overlapping pairs (the same tests, fewer stack moves). */
static int traverse(const sb_sphere_tree *ta, const sb_sphere_tree *tb, int self, sb_pair_list *out,
                    sb_tree_stats *stats)
{
    if (ta->node_count == 0 || tb->node_count == 0)
        return 0;
    const int dim = ta->dim;
    pair_stack s = {0};
    int rc = 0;
    if (self || nodes_overlap(ta, ta->root, tb, tb->root, dim, stats))
        rc = push2(&s, ta->root, tb->root);
#define PUSH_IF_OVERLAP(x, y) (nodes_overlap(ta, (x), tb, (y), dim, stats) ? push2(&s, (x), (y)) : 0)
    while (rc == 0 && s.top > 0) {
        const uint32_t b = s.items[--s.top], a = s.items[--s.top];
        const sb_tree_node *na = &ta->nodes[a], *nb = &tb->nodes[b];
        if (self && a == b) {
            if (na->count > 0)
                rc = leaf_pairs(ta, na, tb, nb, 1, 1, out, stats);
            else
                rc = push2(&s, na->left, na->left) || push2(&s, na->right, na->right) ||
                     PUSH_IF_OVERLAP(na->left, na->right);
            continue;
        }
        /* (a, b) overlap: it was tested when pushed */
        if (na->count > 0 && nb->count > 0) {
            rc = leaf_pairs(ta, na, tb, nb, 0, self, out, stats);
        } else if (na->count > 0 || (nb->count == 0 && nb->radius > na->radius)) {
            rc = PUSH_IF_OVERLAP(a, nb->left) || PUSH_IF_OVERLAP(a, nb->right);
        } else {
            rc = PUSH_IF_OVERLAP(na->left, b) || PUSH_IF_OVERLAP(na->right, b);
        }
    }
#undef PUSH_IF_OVERLAP
    free(s.items);
    return rc ? -1 : 0;
}

int sb_sphere_tree_self_pairs(const sb_sphere_tree *t, sb_pair_list *out, sb_tree_stats *stats)
{
    return traverse(t, t, 1, out, stats);
}

int sb_sphere_tree_cross_pairs(const sb_sphere_tree *a, const sb_sphere_tree *b, sb_pair_list *out,
                               sb_tree_stats *stats)
{
    return traverse(a, b, 0, out, stats);
}

int sb_sphere_tree_query_sphere(const sb_sphere_tree *t, const double *center, double radius, sb_pair_list *out,
                                sb_tree_stats *stats)
{
    if (t->node_count == 0)
        return 0;
    pair_stack s = {0};
    int rc = push2(&s, t->root, 0);
    while (rc == 0 && s.top > 0) {
        s.top--;
        const uint32_t a = s.items[--s.top];
        const sb_tree_node *n = &t->nodes[a];
        if (stats)
            stats->node_tests++;
        if (!overlap(n->center, n->radius, center, radius, t->dim))
            continue;
        if (n->count == 0) {
            rc = push2(&s, n->left, 0) || push2(&s, n->right, 0);
            continue;
        }
        for (uint32_t p = 0; p < n->count && rc == 0; ++p) {
            const uint32_t i = t->order[n->first + p];
            const double *pp = t->packed + 4 * (size_t)(n->first + p);
            if (stats)
                stats->primitive_tests++;
            if (overlap(pp, pp[3], center, radius, t->dim)) {
                rc = pair_reserve(out, 1);
                if (rc == 0) {
                    out->pairs[2 * out->count] = i;
                    out->pairs[2 * out->count + 1] = 0;
                    out->count++;
                }
            }
        }
    }
    free(s.items);
    return rc ? -1 : 0;
}

/* ---- bottom-up: neighbours in Morton order -------------------------------
 * Each centre is quantised to 10 bits per axis (16 in 2-D) inside the
 * set's box and the bits interleaved (a Morton, or Z-order, code), so
 * spheres close in space are mostly close in the sorted order. Runs of
 * SB_TREE_LEAF become leaves; then adjacent nodes are paired level by
 * level until one remains: clustering neighbours from the bottom up. */
typedef struct coded {
    uint64_t code;
    uint32_t index;
} coded;

static int compare_coded(const void *a, const void *b)
{
    const coded *x = a, *y = b;
    if (x->code != y->code)
        return x->code < y->code ? -1 : 1;
    return x->index < y->index ? -1 : (x->index > y->index ? 1 : 0);
}

static uint64_t spread_bits(uint64_t v, int dim)
{
    uint64_t out = 0;
    for (int b = 0; b < 21; ++b)
        out |= ((v >> b) & 1u) << (b * dim);
    return out;
}

static int build_bottom_up(sb_sphere_tree *t)
{
    const size_t n = t->n;
    const int dim = t->dim, bits = dim == 3 ? 10 : 16;
    coded *codes = malloc(sizeof(coded) * n);
    uint32_t *level = malloc(sizeof(uint32_t) * n);
    if (!codes || !level) {
        free(codes), free(level);
        return -1;
    }
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < n; ++i)
        for (int d = 0; d < dim; ++d) {
            const double c = t->centers[i * (size_t)dim + (size_t)d];
            lo[d] = c < lo[d] ? c : lo[d];
            hi[d] = c > hi[d] ? c : hi[d];
        }
    const double cells = (double)((1u << bits) - 1);
    for (size_t i = 0; i < n; ++i) {
        uint64_t code = 0;
        for (int d = 0; d < dim; ++d) {
            const double span = hi[d] - lo[d];
            const double f = span > 0.0 ? (t->centers[i * (size_t)dim + (size_t)d] - lo[d]) / span : 0.0;
            code |= spread_bits((uint64_t)(f * cells), dim) << d;
        }
        codes[i].code = code;
        codes[i].index = (uint32_t)i;
    }
    qsort(codes, n, sizeof(coded), compare_coded);
    for (size_t i = 0; i < n; ++i)
        t->order[i] = codes[i].index;
    free(codes);
    size_t count = 0;
    for (size_t first = 0; first < n; first += SB_TREE_LEAF) {
        sb_tree_node *leaf = &t->nodes[t->node_count];
        leaf->first = (uint32_t)first;
        leaf->count = (uint32_t)(n - first < SB_TREE_LEAF ? n - first : SB_TREE_LEAF);
        leaf->left = leaf->right = 0;
        level[count++] = (uint32_t)t->node_count++;
    }
    while (count > 1) {
        size_t next = 0;
        for (size_t k = 0; k + 1 < count; k += 2) {
            sb_tree_node *parent = &t->nodes[t->node_count];
            parent->count = 0;
            parent->left = level[k];
            parent->right = level[k + 1];
            level[next++] = (uint32_t)t->node_count++;
        }
        if (count % 2)
            level[next++] = level[count - 1];
        count = next;
    }
    t->root = level[0];
    free(level);
    return 0;
}

/* ---- incremental: insert one by one --------------------------------------
 * Each sphere becomes a leaf of its own. From the root, descend into the
 * child whose sphere would grow least by taking the new one in, growing the
 * spheres on the way so they keep containing it; at a leaf, replace it by a
 * new node holding the old leaf and the new one. */
static void merge_spheres(const double *ca, double ra, const double *cb, double rb, int dim, double *c, double *r)
{
    double d[3] = {0, 0, 0}, l2 = 0.0;
    for (int k = 0; k < dim; ++k) {
        d[k] = cb[k] - ca[k];
        l2 += d[k] * d[k];
    }
    const double l = sqrt(l2);
    if (l + rb <= ra) { /* b inside a */
        for (int k = 0; k < 3; ++k)
            c[k] = ca[k];
        *r = ra;
        return;
    }
    if (l + ra <= rb) {
        for (int k = 0; k < 3; ++k)
            c[k] = cb[k];
        *r = rb;
        return;
    }
    const double radius = 0.5 * (l + ra + rb);
    for (int k = 0; k < 3; ++k)
        c[k] = k < dim ? ca[k] + (l > 0.0 ? (radius - ra) / l * d[k] : 0.0) : 0.0;
    *r = radius * (1.0 + RADIUS_MARGIN) + 1e-300;
}

static int build_incremental(sb_sphere_tree *t)
{
    const int dim = t->dim;
    uint32_t *parent = malloc(sizeof(uint32_t) * 2 * t->n);
    if (!parent)
        return -1;
    for (size_t i = 0; i < t->n; ++i) {
        t->order[i] = (uint32_t)i;
        const uint32_t leaf = (uint32_t)t->node_count++;
        sb_tree_node *L = &t->nodes[leaf];
        L->first = (uint32_t)i;
        L->count = 1;
        L->left = L->right = 0;
        for (int k = 0; k < 3; ++k)
            L->center[k] = k < dim ? t->centers[i * (size_t)dim + (size_t)k] : 0.0;
        L->radius = t->radii[i] * (1.0 + RADIUS_MARGIN) + 1e-300;
        if (i == 0) {
            t->root = leaf;
            parent[leaf] = UINT32_MAX;
            continue;
        }
        uint32_t cur = t->root;
        while (t->nodes[cur].count == 0) {
            sb_tree_node *node = &t->nodes[cur];
            merge_spheres(node->center, node->radius, L->center, L->radius, dim, node->center, &node->radius);
            double growth[2];
            for (int c = 0; c < 2; ++c) {
                const sb_tree_node *ch = &t->nodes[c ? node->right : node->left];
                double mc[3], mr;
                merge_spheres(ch->center, ch->radius, L->center, L->radius, dim, mc, &mr);
                growth[c] = mr - ch->radius;
            }
            cur = growth[1] < growth[0] ? node->right : node->left;
        }
        const uint32_t joined = (uint32_t)t->node_count++;
        sb_tree_node *P = &t->nodes[joined];
        sb_tree_node *X = &t->nodes[cur];
        L = &t->nodes[leaf];
        merge_spheres(X->center, X->radius, L->center, L->radius, dim, P->center, &P->radius);
        P->count = 0;
        P->left = cur;
        P->right = leaf;
        const uint32_t up = parent[cur];
        parent[joined] = up;
        parent[cur] = joined;
        parent[leaf] = joined;
        if (up == UINT32_MAX) {
            t->root = joined;
        } else if (t->nodes[up].left == cur) {
            t->nodes[up].left = joined;
        } else {
            t->nodes[up].right = joined;
        }
    }
    free(parent);
    return 0;
}

int sb_sphere_tree_build_with(sb_sphere_tree *t, sb_tree_strategy strategy, int dim, size_t n, const double *centers,
                              const double *radii)
{
    if (strategy == SB_TREE_TOP_DOWN)
        return sb_sphere_tree_build(t, dim, n, centers, radii);
    memset(t, 0, sizeof *t);
    t->dim = dim;
    t->n = n;
    t->centers = centers;
    t->radii = radii;
    if (n == 0)
        return 0;
    t->nodes = malloc(sizeof(sb_tree_node) * 2 * n);
    t->order = malloc(sizeof(uint32_t) * n);
    t->packed = malloc(sizeof(double) * 4 * n);
    t->boxes = malloc(sizeof(double) * 6 * 2 * n);
    if (!t->nodes || !t->order || !t->packed || !t->boxes || (strategy == SB_TREE_BOTTOM_UP ? build_bottom_up(t) : build_incremental(t)) != 0) {
        sb_sphere_tree_free(t);
        return -1;
    }
    t->built_radius_sum = 0.0;
    t->built_radius_sum = refit_sum(t, 1);
    return 0;
}
