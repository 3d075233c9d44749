/* Box2D 2.4 physics for the testbed (see physics.h). */
#include "physics.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <map>
#include <utility>
#include <vector>

namespace {

const float kM = 1.0f / TB_PX_PER_M; /* px -> m */

inline b2Vec2 to_m(float x, float y) { return b2Vec2(x * kM, y * kM); }

inline int64_t orient(nspp_point a, nspp_point b, nspp_point c)
{
    return (int64_t)(b.x - a.x) * (c.y - a.y) - (int64_t)(b.y - a.y) * (c.x - a.x);
}

/* Closed triangle (a, b, c), counter-clockwise, contains p. */
bool in_triangle(nspp_point a, nspp_point b, nspp_point c, nspp_point p)
{
    return orient(a, b, p) >= 0 && orient(b, c, p) >= 0 && orient(c, a, p) >= 0;
}

/* Body identity stored in user data: kind in the low 2 bits, index above. */
inline uintptr_t body_tag(tb_body_kind k, int idx) { return ((uintptr_t)idx << 2) | (uintptr_t)k; }
inline tb_body_kind tag_kind(uintptr_t t) { return (tb_body_kind)(t & 3u); }
inline int tag_index(uintptr_t t) { return (int)(t >> 2); }

} // namespace

extern "C" int64_t tb_area2(const nspp_point *p, int n)
{
    int64_t s = 0;
    for (int i = 0; i < n; i++) {
        const nspp_point a = p[i], b = p[(i + 1) % n];
        s += (int64_t)a.x * b.y - (int64_t)b.x * a.y;
    }
    return s;
}

namespace {

typedef std::vector<int> piece_t; /* indices into the cleaned polygon, counter-clockwise */

/* Vertex count after dropping collinear vertices; -1 if not convex. */
int convex_count(const std::vector<nspp_point> &v, const piece_t &pc)
{
    const size_t m = pc.size();
    int k = 0;
    for (size_t i = 0; i < m; i++) {
        const int64_t o = orient(v[pc[(i + m - 1) % m]], v[pc[i]], v[pc[(i + 1) % m]]);
        if (o < 0)
            return -1;
        if (o > 0)
            k++;
    }
    return k;
}

/* Union of two pieces sharing the edge a->b (in p) / b->a (in q); empty if they don't. */
piece_t try_merge(const piece_t &p, const piece_t &q)
{
    const size_t np = p.size(), nq = q.size();
    for (size_t i = 0; i < np; i++) {
        const int a = p[i], b = p[(i + 1) % np];
        for (size_t j = 0; j < nq; j++) {
            if (q[j] != b || q[(j + 1) % nq] != a)
                continue;
            /* p from b round to a, then q's vertices strictly between a and b. */
            piece_t u;
            for (size_t k = 0; k < np; k++)
                u.push_back(p[(i + 1 + k) % np]);
            for (size_t k = 2; k < nq; k++)
                u.push_back(q[(j + k) % nq]);
            return u;
        }
    }
    return piece_t();
}

} // namespace

extern "C" int tb_decompose(const nspp_point *poly, int n, tb_convex *out, int max)
{
    if (n < 3)
        return -1;
    /* Counter-clockwise copy without collinear vertices (they add nothing to the shape). */
    std::vector<nspp_point> v(poly, poly + n);
    if (tb_area2(poly, n) < 0)
        std::reverse(v.begin(), v.end());
    for (bool again = true; again && v.size() >= 3;) {
        again = false;
        for (size_t i = 0; i < v.size(); i++) {
            const size_t m = v.size();
            if (orient(v[(i + m - 1) % m], v[i], v[(i + 1) % m]) == 0) {
                v.erase(v.begin() + (long)i);
                again = true;
                break;
            }
        }
    }
    if (v.size() < 3 || tb_area2(v.data(), (int)v.size()) <= 0)
        return -1;

    /* Ear clipping with exact predicates. */
    std::vector<piece_t> pieces;
    std::vector<int> rest;
    for (size_t i = 0; i < v.size(); i++)
        rest.push_back((int)i);
    while (rest.size() > 3) {
        const size_t m = rest.size();
        bool clipped = false;
        for (size_t i = 0; i < m && !clipped; i++) {
            const int a = rest[(i + m - 1) % m], b = rest[i], c = rest[(i + 1) % m];
            const int64_t o = orient(v[a], v[b], v[c]);
            if (o == 0) {
                /* Straight vertex left by an earlier clip: drop it (zero-area ear). */
                rest.erase(rest.begin() + (long)i);
                clipped = true;
                break;
            }
            if (o < 0)
                continue; /* reflex */
            bool empty = true;
            for (size_t k = 0; k < m && empty; k++) {
                const int p = rest[k];
                if (p == a || p == b || p == c)
                    continue;
                if (in_triangle(v[a], v[b], v[c], v[p]))
                    empty = false;
            }
            if (!empty)
                continue;
            pieces.push_back(piece_t{a, b, c});
            rest.erase(rest.begin() + (long)i);
            clipped = true;
        }
        if (!clipped)
            return -1; /* not simple */
    }
    if (orient(v[rest[0]], v[rest[1]], v[rest[2]]) > 0)
        pieces.push_back(piece_t{rest[0], rest[1], rest[2]});

    /* Greedy merging (Hertel-Mehlhorn style): join neighbours while convex and <= 8. */
    for (bool merged = true; merged;) {
        merged = false;
        for (size_t i = 0; i < pieces.size() && !merged; i++) {
            for (size_t j = i + 1; j < pieces.size() && !merged; j++) {
                piece_t u = try_merge(pieces[i], pieces[j]);
                if (u.empty())
                    continue;
                const int k = convex_count(v, u);
                if (k < 3 || k > TB_CONVEX_MAX)
                    continue;
                pieces[i] = u;
                pieces.erase(pieces.begin() + (long)j);
                merged = true;
            }
        }
    }

    if ((int)pieces.size() > max)
        return -1;
    int count = 0;
    for (const piece_t &pc : pieces) {
        tb_convex cv;
        cv.n = 0;
        const size_t m = pc.size();
        for (size_t i = 0; i < m; i++) {
            const int64_t o = orient(v[pc[(i + m - 1) % m]], v[pc[i]], v[pc[(i + 1) % m]]);
            if (o > 0) {
                if (cv.n == TB_CONVEX_MAX)
                    return -1;
                cv.v[cv.n++] = v[pc[i]];
            }
        }
        if (cv.n < 3)
            continue; /* zero-area sliver: contributes no area */
        out[count++] = cv;
    }
    return count > 0 ? count : -1;
}

/* ------------------------------------------------------------------ world */

namespace {

class Listener : public b2ContactListener {
public:
    struct Touch {
        int fixtures = 0;   /* touching fixture pairs of the two bodies */
        nspp_vec point{};   /* where the first one began, px */
    };
    std::map<std::pair<uintptr_t, uintptr_t>, Touch> active;
    std::vector<tb_contact> pending; /* begin/end of robot contacts since the last take */
    tb_collisions c{};

    static std::pair<uintptr_t, uintptr_t> key(b2Contact *ct)
    {
        uintptr_t a = ct->GetFixtureA()->GetBody()->GetUserData().pointer;
        uintptr_t b = ct->GetFixtureB()->GetBody()->GetUserData().pointer;
        if (a > b)
            std::swap(a, b);
        return std::make_pair(a, b);
    }
    /* A robot's side of the pair: the robot (lower index first for two robots) and the other body. */
    void note(std::pair<uintptr_t, uintptr_t> k, int begin, nspp_vec point)
    {
        const tb_body_kind ka = tag_kind(k.first), kb = tag_kind(k.second);
        if (ka != TB_BODY_ROBOT && kb != TB_BODY_ROBOT)
            return;
        const uintptr_t robot = ka == TB_BODY_ROBOT ? k.first : k.second;
        const uintptr_t other = ka == TB_BODY_ROBOT ? k.second : k.first;
        tb_contact e;
        e.begin = begin;
        e.robot = tag_index(robot);
        e.other = tag_kind(other);
        e.other_index = tag_index(other);
        e.point_px = point;
        pending.push_back(e);
    }
    void BeginContact(b2Contact *ct) override
    {
        const auto k = key(ct);
        Touch &t = active[k];
        if (t.fixtures++ > 0)
            return; /* another fixture pair of the same two bodies */
        b2WorldManifold wm;
        ct->GetWorldManifold(&wm);
        const int np = ct->GetManifold()->pointCount;
        b2Vec2 p(0.0f, 0.0f);
        for (int i = 0; i < np; i++)
            p += wm.points[i];
        if (np > 0)
            p *= 1.0f / (float)np;
        else
            p = 0.5f * (ct->GetFixtureA()->GetBody()->GetPosition() + ct->GetFixtureB()->GetBody()->GetPosition());
        t.point = nspp_vec{p.x * TB_PX_PER_M, p.y * TB_PX_PER_M};
        note(k, 1, t.point);
        const tb_body_kind ka = tag_kind(k.first), kb = tag_kind(k.second);
        if (ka == TB_BODY_ROBOT && kb == TB_BODY_ROBOT) {
            c.robot_robot++;
        } else if (ka == TB_BODY_ROBOT || kb == TB_BODY_ROBOT) {
            const tb_body_kind other = ka == TB_BODY_ROBOT ? kb : ka;
            c.robot_obstacle++;
            if (other == TB_BODY_WALL)
                c.robot_wall++;
            else if (other == TB_BODY_MOVER)
                c.robot_mover++;
        }
    }
    void EndContact(b2Contact *ct) override
    {
        const auto k = key(ct);
        auto it = active.find(k);
        if (it != active.end() && --it->second.fixtures <= 0) {
            note(k, 0, it->second.point); /* the manifold is empty once apart: report where it began */
            active.erase(it);
        }
    }
};

} // namespace

struct tb_physics {
    b2World world{b2Vec2(0.0f, 0.0f)};
    Listener listener;
    std::vector<b2Body *> robots, movers;
    int n_obstacles = 0;
};

extern "C" tb_physics *tb_physics_new(float w, float h, int circle)
{
    tb_physics *ph = new (std::nothrow) tb_physics;
    if (!ph)
        return nullptr;
    ph->world.SetAllowSleeping(false);
    ph->world.SetContactListener(&ph->listener);

    b2BodyDef bd;
    bd.type = b2_staticBody;
    bd.userData.pointer = body_tag(TB_BODY_WALL, 0);
    b2Body *wall = ph->world.CreateBody(&bd);
    std::vector<b2Vec2> ring;
    if (circle) {
        const float cx = w * 0.5f, cy = h * 0.5f, r = std::fmin(w, h) * 0.5f;
        for (int i = 0; i < TB_CIRCLE_SEGMENTS; i++) {
            const double t = 2.0 * M_PI * i / TB_CIRCLE_SEGMENTS;
            ring.push_back(to_m(cx + r * (float)std::cos(t), cy + r * (float)std::sin(t)));
        }
    } else {
        ring = {to_m(0, 0), to_m(w, 0), to_m(w, h), to_m(0, h)};
    }
    for (size_t i = 0; i < ring.size(); i++) {
        b2EdgeShape e;
        e.SetTwoSided(ring[i], ring[(i + 1) % ring.size()]);
        wall->CreateFixture(&e, 0.0f);
    }
    return ph;
}

extern "C" void tb_physics_free(tb_physics *ph) { delete ph; }

extern "C" int tb_physics_add_obstacle(tb_physics *ph, const nspp_point *poly, int n)
{
    b2BodyDef bd;
    bd.type = b2_staticBody;
    bd.userData.pointer = body_tag(TB_BODY_OBSTACLE, ph->n_obstacles++);
    b2Body *body = ph->world.CreateBody(&bd);
    std::vector<tb_convex> pieces((size_t)(n > 3 ? n : 3));
    const int k = tb_decompose(poly, n, pieces.data(), (int)pieces.size());
    if (k <= 0) {
        for (int i = 0; i < n; i++) {
            const nspp_point a = poly[i], b = poly[(i + 1) % n];
            if (a.x == b.x && a.y == b.y)
                continue;
            b2EdgeShape e;
            e.SetTwoSided(to_m((float)a.x, (float)a.y), to_m((float)b.x, (float)b.y));
            body->CreateFixture(&e, 0.0f);
        }
        return -1;
    }
    for (int p = 0; p < k; p++) {
        b2Vec2 pts[TB_CONVEX_MAX];
        for (int i = 0; i < pieces[(size_t)p].n; i++)
            pts[i] = to_m((float)pieces[(size_t)p].v[i].x, (float)pieces[(size_t)p].v[i].y);
        b2PolygonShape s;
        s.Set(pts, pieces[(size_t)p].n);
        body->CreateFixture(&s, 0.0f);
    }
    return k;
}

extern "C" int tb_physics_add_robot(tb_physics *ph, nspp_vec pos, float heading, float radius)
{
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position = to_m(pos.x, pos.y);
    bd.angle = heading;
    bd.bullet = true;
    bd.userData.pointer = body_tag(TB_BODY_ROBOT, (int)ph->robots.size());
    b2Body *b = ph->world.CreateBody(&bd);
    b2CircleShape c;
    c.m_radius = radius * kM;
    b2FixtureDef fd;
    fd.shape = &c;
    fd.density = 1.0f;
    fd.friction = 0.3f;
    b->CreateFixture(&fd);
    ph->robots.push_back(b);
    return (int)ph->robots.size() - 1;
}

extern "C" int tb_physics_add_mover(tb_physics *ph, nspp_vec pos, float radius)
{
    b2BodyDef bd;
    bd.type = b2_kinematicBody;
    bd.position = to_m(pos.x, pos.y);
    bd.userData.pointer = body_tag(TB_BODY_MOVER, (int)ph->movers.size());
    b2Body *b = ph->world.CreateBody(&bd);
    b2CircleShape c;
    c.m_radius = radius * kM;
    b->CreateFixture(&c, 0.0f);
    ph->movers.push_back(b);
    return (int)ph->movers.size() - 1;
}

extern "C" void tb_physics_drive(tb_physics *ph, int i, float vl, float vr, float l)
{
    b2Body *b = ph->robots[(size_t)i];
    const float v = 0.5f * (vr + vl);
    const float w = (vr - vl) / (2.0f * l);
    const float a = b->GetAngle();
    b->SetLinearVelocity(b2Vec2(v * std::cos(a) * kM, v * std::sin(a) * kM));
    b->SetAngularVelocity(w);
}

extern "C" void tb_physics_move_mover(tb_physics *ph, int k, nspp_vec target, float dt)
{
    b2Body *b = ph->movers[(size_t)k];
    const b2Vec2 t = to_m(target.x, target.y);
    const b2Vec2 p = b->GetPosition();
    b->SetLinearVelocity(b2Vec2((t.x - p.x) / dt, (t.y - p.y) / dt));
}

extern "C" void tb_physics_step(tb_physics *ph, float dt)
{
    ph->world.Step(dt, 8, 3);
    /* Box2D updates contacts at the start of a step: a zero-length step runs only that
     * update, so a contact that this step's motion made begins in this step (the tick
     * the event log names) rather than in the next. It moves nothing: the solver and
     * the time-of-impact pass skip dt = 0 and the warm-start ratio is kept. */
    ph->world.Step(0.0f, 8, 3);
}

extern "C" nspp_vec tb_physics_robot_pos(const tb_physics *ph, int i)
{
    const b2Vec2 p = ph->robots[(size_t)i]->GetPosition();
    return nspp_vec{p.x * TB_PX_PER_M, p.y * TB_PX_PER_M};
}

extern "C" float tb_physics_robot_heading(const tb_physics *ph, int i)
{
    /* Wrap to (-pi, pi]. */
    const double a = ph->robots[(size_t)i]->GetAngle();
    return (float)std::atan2(std::sin(a), std::cos(a));
}

extern "C" nspp_vec tb_physics_robot_vel(const tb_physics *ph, int i)
{
    const b2Vec2 v = ph->robots[(size_t)i]->GetLinearVelocity();
    return nspp_vec{v.x * TB_PX_PER_M, v.y * TB_PX_PER_M};
}

extern "C" nspp_vec tb_physics_mover_pos(const tb_physics *ph, int k)
{
    const b2Vec2 p = ph->movers[(size_t)k]->GetPosition();
    return nspp_vec{p.x * TB_PX_PER_M, p.y * TB_PX_PER_M};
}

extern "C" tb_collisions tb_physics_collisions(const tb_physics *ph) { return ph->listener.c; }

extern "C" int tb_physics_take_contacts(tb_physics *ph, tb_contact *out, int max)
{
    const int n = (int)ph->listener.pending.size();
    for (int i = 0; i < n && i < max; i++)
        out[i] = ph->listener.pending[(size_t)i];
    ph->listener.pending.clear();
    return n;
}
