#include "sim/joint_angle.hpp"

#include <cmath>
#include <cstring>

#include "gp/libm.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace sim {

namespace {

// Each helper is the ODE function named beside it, term for term: the
// order of the additions is what makes the bits the same.

// dCalcVectorDot3.
inline double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// dMultiply0_331: a rotation (3 rows of 4) times a vector.
inline void rotate(const double* r, const double* v, double* out) {
	out[0] = r[0] * v[0] + r[1] * v[1] + r[2] * v[2];
	out[1] = r[4] * v[0] + r[5] * v[1] + r[6] * v[2];
	out[2] = r[8] * v[0] + r[9] * v[1] + r[10] * v[2];
}

// A vector in a body's frame (rotation r, 3 rows of 4) in the world, and
// back: r v and its transpose times v; a null r is the world's own frame.
inline void to_world(const double* r, const double* v, double* out) {
	if (r) rotate(r, v, out);
	else std::memcpy(out, v, 3 * sizeof(double));
}
inline void in_frame(const double* r, const double* v, double* out) {
	if (!r) {
		std::memcpy(out, v, 3 * sizeof(double));
		return;
	}
	for (int i = 0; i < 3; i++) out[i] = r[i] * v[0] + r[4 + i] * v[1] + r[8 + i] * v[2];
}

inline void cross3(const double* a, const double* b, double* out) {
	out[0] = a[1] * b[2] - a[2] * b[1], out[1] = a[2] * b[0] - a[0] * b[2], out[2] = a[0] * b[1] - a[1] * b[0];
}

// dQMultiply1: conj(b) c.
inline void qmul1(double* a, const double* b, const double* c) {
	a[0] = b[0] * c[0] + b[1] * c[1] + b[2] * c[2] + b[3] * c[3];
	a[1] = b[0] * c[1] - b[1] * c[0] - b[2] * c[3] + b[3] * c[2];
	a[2] = b[0] * c[2] - b[2] * c[0] - b[3] * c[1] + b[1] * c[3];
	a[3] = b[0] * c[3] - b[3] * c[0] - b[1] * c[2] + b[2] * c[1];
}

// dQMultiply2: b conj(c).
inline void qmul2(double* a, const double* b, const double* c) {
	a[0] = b[0] * c[0] + b[1] * c[1] + b[2] * c[2] + b[3] * c[3];
	a[1] = -b[0] * c[1] + b[1] * c[0] - b[2] * c[3] + b[3] * c[2];
	a[2] = -b[0] * c[2] + b[2] * c[0] - b[3] * c[1] + b[1] * c[3];
	a[3] = -b[0] * c[3] + b[3] * c[0] - b[1] * c[2] + b[2] * c[1];
}

// getHingeAngleFromRelativeQuat: the angle of a relative rotation about an
// axis, in (-pi, pi], with ODE's sign; in two halves, the operands of its
// atan2 and what is made of the atan2, as the two-lane getters take them
// (about_atan2 and about_angle2 below).
inline void about_operands(const double* q, const double* axis, double* y, double* x) {
	double cos_half = q[0];
	*y = std::sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
	*x = dot3(q + 1, axis) >= 0 ? cos_half : -cos_half;
}
inline double about_angle(double atan2_of_operands) {
	double theta = 2 * atan2_of_operands;
	if (theta > M_PI) theta -= 2 * M_PI;
	return -theta;
}
inline double angle_about(const double* q, const double* axis) {
	double y, x;
	about_operands(q, axis, &y, &x);
	return about_angle(std::atan2(y, x));
}

// dRFrom2Axes then dQfromR: the quaternion of the frame whose x is a and
// whose y is b made perpendicular to it.  False for a vanishing axis, where
// ODE leaves the frame unset.
inline bool frame_quaternion(const double* a, const double* b, double* q) {
	double ax = a[0], ay = a[1], az = a[2], bx = b[0], by = b[1], bz = b[2];
	double l = std::sqrt(ax * ax + ay * ay + az * az);
	if (l <= 0) return false;
	l = 1.0 / l;
	ax *= l, ay *= l, az *= l;
	double k = ax * bx + ay * by + az * bz;
	bx -= k * ax, by -= k * ay, bz -= k * az;
	l = std::sqrt(bx * bx + by * by + bz * bz);
	if (l <= 0) return false;
	l = 1.0 / l;
	bx *= l, by *= l, bz *= l;
	// The frame's rows: (r00 r01 r02), (r10 r11 r12), (r20 r21 r22).
	const double r00 = ax, r10 = ay, r20 = az, r01 = bx, r11 = by, r21 = bz;
	const double r02 = -by * az + ay * bz, r12 = -bz * ax + az * bx, r22 = -bx * ay + ax * by;
	double tr = r00 + r11 + r22, s;
	if (tr >= 0) {
		s = std::sqrt(tr + 1);
		q[0] = 0.5 * s;
		s = 0.5 * (1.0 / s);
		q[1] = (r21 - r12) * s;
		q[2] = (r02 - r20) * s;
		q[3] = (r10 - r01) * s;
		return true;
	}
	// The largest diagonal element i picks the case, as ODE does; j and m
	// follow it round (0 1 2, 1 2 0, 2 0 1), and each case is the same
	// arithmetic on its own elements.
	const double r[3][3] = {{r00, r01, r02}, {r10, r11, r12}, {r20, r21, r22}};
	const int i = r11 > r00 ? (r22 > r11 ? 2 : 1) : (r22 > r00 ? 2 : 0);
	const int j = (i + 1) % 3, m = (i + 2) % 3;
	s = std::sqrt((r[i][i] - (r[j][j] + r[m][m])) + 1);
	q[1 + i] = 0.5 * s;
	s = 0.5 * (1.0 / s);
	q[1 + j] = (r[i][j] + r[j][i]) * s;
	q[1 + m] = (r[m][i] + r[i][m]) * s;
	q[0] = (r[m][j] - r[j][m]) * s;
	return true;
}

// setAxes: a direction in the world, normalised by ODE, in a body's frame
// (the transpose of its rotation, dMultiply1_331).
void to_body(const double* r, const double* dir, double* out) {
	dVector3 n = {dir[0], dir[1], dir[2], 0};
	dNormalize3(n);
	dMultiply1_331(out, r, n);
}

// computeInitialRelativeRotations of a universal joint: body's conj(q)
// times the cross frame (ODE's own functions, once).
void initial_relative(const double* q, const double* a, const double* b, double* qrel) {
	dMatrix3 r;
	dQuaternion cross;
	dRFrom2Axes(r, a[0], a[1], a[2], b[0], b[1], b[2]);
	dQfromR(cross, r);
	dQMultiply1(qrel, q, cross);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

#if defined(__SSE2__)
// A universal joint's two angles as two lanes of SSE2 registers: lane 0
// angle 1's operations, lane 1 angle 2's, each the scalar functions' above
// (frame_quaternion, qmul1, qmul2, about_operands) one for one, so the same
// bits; the two chains of square roots and divisions become one.
using V = __m128d;
inline V lanes(double lane0, double lane1) { return _mm_set_pd(lane1, lane0); }
inline V add(V a, V b) { return _mm_add_pd(a, b); }
inline V sub(V a, V b) { return _mm_sub_pd(a, b); }
inline V mul(V a, V b) { return _mm_mul_pd(a, b); }
inline V neg(V a) { return _mm_xor_pd(a, _mm_set1_pd(-0.0)); }
// mask's lanes of a, the others of b.
inline V pick(V mask, V a, V b) { return _mm_or_pd(_mm_and_pd(mask, a), _mm_andnot_pd(mask, b)); }

// frame_quaternion in each lane of N registers' pairs of lanes (a[r], b[r]
// and q[r] the r-th's axes and quaternion); false where any lane's frame
// vanishes.  Its case (the trace, else the largest diagonal element i) is
// picked per lane: every case's square root operand and products are
// worked out, and each lane keeps its own case's.  Each stage is written
// for all N one after another, so that their chains of square roots and
// divisions overlap (two universal joints' frames, one after the other,
// overlapped much less: each is a couple of hundred instructions).  Inline
// always: out of line, its operands and results go through memory (about
// 40 instructions a step more, and slower).
template <int N>
__attribute__((always_inline)) inline bool frame_quaternions(const V (*a)[3], const V (*b)[3], V (*q)[4]) {
	const V zero = _mm_setzero_pd(), one = _mm_set1_pd(1), half = _mm_set1_pd(0.5);
	V ax[N], ay[N], az[N], bx[N], by[N], bz[N], l[N];
	V vanish = zero;
#pragma GCC unroll 2
	for (int r = 0; r < N; r++) {
		ax[r] = a[r][0], ay[r] = a[r][1], az[r] = a[r][2], bx[r] = b[r][0], by[r] = b[r][1], bz[r] = b[r][2];
		l[r] = _mm_sqrt_pd(add(add(mul(ax[r], ax[r]), mul(ay[r], ay[r])), mul(az[r], az[r])));
		vanish = _mm_or_pd(vanish, _mm_cmple_pd(l[r], zero));
	}
	if (_mm_movemask_pd(vanish)) return false;
#pragma GCC unroll 2
	for (int r = 0; r < N; r++) {
		l[r] = _mm_div_pd(one, l[r]);
		ax[r] = mul(ax[r], l[r]), ay[r] = mul(ay[r], l[r]), az[r] = mul(az[r], l[r]);
		const V k = add(add(mul(ax[r], bx[r]), mul(ay[r], by[r])), mul(az[r], bz[r]));
		bx[r] = sub(bx[r], mul(k, ax[r])), by[r] = sub(by[r], mul(k, ay[r])), bz[r] = sub(bz[r], mul(k, az[r]));
		l[r] = _mm_sqrt_pd(add(add(mul(bx[r], bx[r]), mul(by[r], by[r])), mul(bz[r], bz[r])));
		vanish = _mm_or_pd(vanish, _mm_cmple_pd(l[r], zero));
	}
	if (_mm_movemask_pd(vanish)) return false;
	V r22[N], t[N], i1[N], i2[N], s[N];
#pragma GCC unroll 2
	for (int r = 0; r < N; r++) {
		l[r] = _mm_div_pd(one, l[r]);
		bx[r] = mul(bx[r], l[r]), by[r] = mul(by[r], l[r]), bz[r] = mul(bz[r], l[r]);
		const V r00 = ax[r], r11 = by[r];
		r22[r] = add(mul(neg(bx[r]), ay[r]), mul(ax[r], by[r]));
		const V tr = add(add(r00, r11), r22[r]);
		t[r] = _mm_cmpge_pd(tr, zero);
		// i = r11 > r00 ? (r22 > r11 ? 2 : 1) : (r22 > r00 ? 2 : 0).
		const V g10 = _mm_cmpgt_pd(r11, r00), g21 = _mm_cmpgt_pd(r22[r], r11), g20 = _mm_cmpgt_pd(r22[r], r00);
		i1[r] = _mm_andnot_pd(g21, g10), i2[r] = _mm_or_pd(_mm_and_pd(g10, g21), _mm_andnot_pd(g10, g20));
		const V arg = pick(t[r], add(tr, one),
		                   pick(i1[r], add(sub(r11, add(r22[r], r00)), one),
		                        pick(i2[r], add(sub(r22[r], add(r00, r11)), one), add(sub(r00, add(r11, r22[r])), one))));
		s[r] = _mm_sqrt_pd(arg);
	}
#pragma GCC unroll 2
	for (int r = 0; r < N; r++) {
		// The frame's rows: (r00 r01 r02), (r10 r11 r12), (r20 r21 r22).
		const V r10 = ay[r], r20 = az[r], r01 = bx[r], r21 = bz[r];
		const V r02 = add(mul(neg(by[r]), az[r]), mul(ay[r], bz[r])), r12 = add(mul(neg(bz[r]), ax[r]), mul(az[r], bx[r]));
		const V h = mul(half, s[r]);
		const V u = mul(half, _mm_div_pd(one, s[r]));
		const V d0 = mul(sub(r21, r12), u), d1 = mul(sub(r02, r20), u), d2 = mul(sub(r10, r01), u);
		const V s01 = mul(add(r01, r10), u), s02 = mul(add(r20, r02), u), s12 = mul(add(r12, r21), u);
		const V T = t[r], I1 = i1[r], I2 = i2[r];
		q[r][0] = pick(T, h, pick(I1, d1, pick(I2, d2, d0)));
		q[r][1] = pick(T, d0, pick(I1, s01, pick(I2, s02, h)));
		q[r][2] = pick(T, d1, pick(I1, h, pick(I2, s12, s01)));
		q[r][3] = pick(T, d2, pick(I1, s12, pick(I2, h, s02)));
	}
	return true;
}

// qmul1 and qmul2 in each lane.
inline void qmul1_2(V* a, const V* b, const V* c) {
	a[0] = add(add(add(mul(b[0], c[0]), mul(b[1], c[1])), mul(b[2], c[2])), mul(b[3], c[3]));
	a[1] = add(sub(sub(mul(b[0], c[1]), mul(b[1], c[0])), mul(b[2], c[3])), mul(b[3], c[2]));
	a[2] = add(sub(sub(mul(b[0], c[2]), mul(b[2], c[0])), mul(b[3], c[1])), mul(b[1], c[3]));
	a[3] = add(sub(sub(mul(b[0], c[3]), mul(b[3], c[0])), mul(b[1], c[2])), mul(b[2], c[1]));
}
inline void qmul2_2(V* a, const V* b, const V* c) {
	const V nb0 = neg(b[0]);
	a[0] = add(add(add(mul(b[0], c[0]), mul(b[1], c[1])), mul(b[2], c[2])), mul(b[3], c[3]));
	a[1] = add(sub(add(mul(nb0, c[1]), mul(b[1], c[0])), mul(b[2], c[3])), mul(b[3], c[2]));
	a[2] = add(sub(add(mul(nb0, c[2]), mul(b[2], c[0])), mul(b[3], c[1])), mul(b[1], c[3]));
	a[3] = add(sub(add(mul(nb0, c[3]), mul(b[3], c[0])), mul(b[1], c[2])), mul(b[2], c[1]));
}

inline V load(const double* lanes) { return _mm_loadu_pd(lanes); }
// v's lanes into the angles asked for (a null one is not wanted).
inline void store_lanes(const V v, double* lane0, double* lane1) {
	if (lane0) _mm_storel_pd(lane0, v);
	if (lane1) _mm_storeh_pd(lane1, v);
}

// about_operands in each lane.
inline void about_operands2(const V* q, const V* axis, V* y, V* x) {
	*y = _mm_sqrt_pd(add(add(mul(q[1], q[1]), mul(q[2], q[2])), mul(q[3], q[3])));
	const V d = add(add(mul(q[1], axis[0]), mul(q[2], axis[1])), mul(q[3], axis[2]));
	*x = pick(_mm_cmpge_pd(d, _mm_setzero_pd()), q[0], neg(q[0]));
}
// And their atan2s (gp::atan2_2).
inline V about_atan2(const V* q, const V* axis) {
	V y, x;
	about_operands2(q, axis, &y, &x);
	return V(gp::atan2_2(gp::Pair(y), gp::Pair(x)));
}

// about_angle in each lane, the sign then flipped where flip's is set:
// theta is 2a folded into (-pi, pi], and the angle -theta.
inline V about_angle2(V a, V flip) {
	V theta = mul(_mm_set1_pd(2), a);
	theta = pick(_mm_cmpgt_pd(theta, _mm_set1_pd(M_PI)), sub(theta, _mm_set1_pd(2 * M_PI)), theta);
	return _mm_xor_pd(neg(theta), flip);
}
#endif

#if defined(__x86_64__)
// The same in AVX's four-lane registers (universals_and_hinges_four): each
// lane the scalar functions' operations, as in the two-lane ones above.  A
// compare's predicate is the SSE2 one's (cmpge is GE_OS, false for a NaN).
#define AVX __attribute__((target("avx"), always_inline)) inline
using Q = __m256d;
AVX Q add(Q a, Q b) { return _mm256_add_pd(a, b); }
AVX Q sub(Q a, Q b) { return _mm256_sub_pd(a, b); }
AVX Q mul(Q a, Q b) { return _mm256_mul_pd(a, b); }
AVX Q neg(Q a) { return _mm256_xor_pd(a, _mm256_set1_pd(-0.0)); }
AVX Q pick(Q mask, Q a, Q b) { return _mm256_or_pd(_mm256_and_pd(mask, a), _mm256_andnot_pd(mask, b)); }
// Two lanes from a (lanes 0 and 1) and two from b (2 and 3).
AVX Q quad(const double* a, const double* b) {
	return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(a)), _mm_loadu_pd(b), 1);
}
// Element e of four 4-vectors (quaternions, or rows of rotations, padded
// to 4), lane by lane: (a[e], b[e], c[e], d[e]) for e = 0 .. 3 into v[e].
// Two loads a pair of lanes, and the unpacks sort them.
AVX void transpose(const double* a, const double* b, const double* c, const double* d, Q* v, int n) {
	const Q ac01 = quad(a, c), bd01 = quad(b, d);
	v[0] = _mm256_unpacklo_pd(ac01, bd01), v[1] = _mm256_unpackhi_pd(ac01, bd01);
	const Q ac23 = quad(a + 2, c + 2), bd23 = quad(b + 2, d + 2);
	v[2] = _mm256_unpacklo_pd(ac23, bd23);
	if (n == 4) v[3] = _mm256_unpackhi_pd(ac23, bd23);
}

// frame_quaternions<1> in four lanes.
AVX bool frame_quaternion4(const Q* a, const Q* b, Q* q) {
	const Q zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1), half = _mm256_set1_pd(0.5);
	Q ax = a[0], ay = a[1], az = a[2], bx = b[0], by = b[1], bz = b[2];
	Q l = _mm256_sqrt_pd(add(add(mul(ax, ax), mul(ay, ay)), mul(az, az)));
	if (_mm256_movemask_pd(_mm256_cmp_pd(l, zero, _CMP_LE_OS))) return false;
	l = _mm256_div_pd(one, l);
	ax = mul(ax, l), ay = mul(ay, l), az = mul(az, l);
	const Q k = add(add(mul(ax, bx), mul(ay, by)), mul(az, bz));
	bx = sub(bx, mul(k, ax)), by = sub(by, mul(k, ay)), bz = sub(bz, mul(k, az));
	l = _mm256_sqrt_pd(add(add(mul(bx, bx), mul(by, by)), mul(bz, bz)));
	if (_mm256_movemask_pd(_mm256_cmp_pd(l, zero, _CMP_LE_OS))) return false;
	l = _mm256_div_pd(one, l);
	bx = mul(bx, l), by = mul(by, l), bz = mul(bz, l);
	const Q r00 = ax, r11 = by;
	const Q r22 = add(mul(neg(bx), ay), mul(ax, by));
	const Q tr = add(add(r00, r11), r22);
	const Q t = _mm256_cmp_pd(tr, zero, _CMP_GE_OS);
	const Q g10 = _mm256_cmp_pd(r11, r00, _CMP_GT_OS), g21 = _mm256_cmp_pd(r22, r11, _CMP_GT_OS),
	        g20 = _mm256_cmp_pd(r22, r00, _CMP_GT_OS);
	const Q i1 = _mm256_andnot_pd(g21, g10), i2 = _mm256_or_pd(_mm256_and_pd(g10, g21), _mm256_andnot_pd(g10, g20));
	const Q arg = pick(t, add(tr, one),
	                   pick(i1, add(sub(r11, add(r22, r00)), one),
	                        pick(i2, add(sub(r22, add(r00, r11)), one), add(sub(r00, add(r11, r22)), one))));
	const Q s = _mm256_sqrt_pd(arg);
	const Q r10 = ay, r20 = az, r01 = bx, r21 = bz;
	const Q r02 = add(mul(neg(by), az), mul(ay, bz)), r12 = add(mul(neg(bz), ax), mul(az, bx));
	const Q h = mul(half, s);
	const Q u = mul(half, _mm256_div_pd(one, s));
	const Q d0 = mul(sub(r21, r12), u), d1 = mul(sub(r02, r20), u), d2 = mul(sub(r10, r01), u);
	const Q s01 = mul(add(r01, r10), u), s02 = mul(add(r20, r02), u), s12 = mul(add(r12, r21), u);
	q[0] = pick(t, h, pick(i1, d1, pick(i2, d2, d0)));
	q[1] = pick(t, d0, pick(i1, s01, pick(i2, s02, h)));
	q[2] = pick(t, d1, pick(i1, h, pick(i2, s12, s01)));
	q[3] = pick(t, d2, pick(i1, s12, pick(i2, h, s02)));
	return true;
}

AVX void qmul1_4(Q* a, const Q* b, const Q* c) {
	a[0] = add(add(add(mul(b[0], c[0]), mul(b[1], c[1])), mul(b[2], c[2])), mul(b[3], c[3]));
	a[1] = add(sub(sub(mul(b[0], c[1]), mul(b[1], c[0])), mul(b[2], c[3])), mul(b[3], c[2]));
	a[2] = add(sub(sub(mul(b[0], c[2]), mul(b[2], c[0])), mul(b[3], c[1])), mul(b[1], c[3]));
	a[3] = add(sub(sub(mul(b[0], c[3]), mul(b[3], c[0])), mul(b[1], c[2])), mul(b[2], c[1]));
}
AVX void qmul2_4(Q* a, const Q* b, const Q* c) {
	const Q nb0 = neg(b[0]);
	a[0] = add(add(add(mul(b[0], c[0]), mul(b[1], c[1])), mul(b[2], c[2])), mul(b[3], c[3]));
	a[1] = add(sub(add(mul(nb0, c[1]), mul(b[1], c[0])), mul(b[2], c[3])), mul(b[3], c[2]));
	a[2] = add(sub(add(mul(nb0, c[2]), mul(b[2], c[0])), mul(b[3], c[1])), mul(b[1], c[3]));
	a[3] = add(sub(add(mul(nb0, c[3]), mul(b[3], c[0])), mul(b[1], c[2])), mul(b[2], c[1]));
}
AVX void about_operands4(const Q* q, const Q* axis, Q* y, Q* x) {
	*y = _mm256_sqrt_pd(add(add(mul(q[1], q[1]), mul(q[2], q[2])), mul(q[3], q[3])));
	const Q d = add(add(mul(q[1], axis[0]), mul(q[2], axis[1])), mul(q[3], axis[2]));
	*x = pick(_mm256_cmp_pd(d, _mm256_setzero_pd(), _CMP_GE_OS), q[0], neg(q[0]));
}
AVX Q about_angle4(Q a, Q flip) {
	Q theta = mul(_mm256_set1_pd(2), a);
	theta = pick(_mm256_cmp_pd(theta, _mm256_set1_pd(M_PI), _CMP_GT_OS), sub(theta, _mm256_set1_pd(2 * M_PI)), theta);
	return _mm256_xor_pd(neg(theta), flip);
}
// v's lanes into the four angles asked for (a null one is not wanted).
AVX void store_quad(Q v, double* const out[4]) {
	store_lanes(_mm256_castpd256_pd128(v), out[0], out[1]);
	store_lanes(_mm256_extractf128_pd(v, 1), out[2], out[3]);
}
#undef AVX
#endif

}  // namespace

JointAngles::JointAngles(dJointID joint, const double* dir, const double* dir2) : joint_(joint), universal_(dir2 != nullptr) {
	dBodyID b1 = dJointGetBody(joint, 0), b2 = dJointGetBody(joint, 1);
	if (!b1 || !b2) return;
	q1_ = dBodyGetQuaternion(b1), q2_ = dBodyGetQuaternion(b2);
	r1_ = dBodyGetRotation(b1), r2_ = dBodyGetRotation(b2);
	w1_ = dBodyGetAngularVel(b1), w2_ = dBodyGetAngularVel(b2);
	to_body(r1_, dir, axis1_);
	if (!universal_) {
		dQMultiply1(qrel1_, q1_, q2_);
		fast_ = true;
		fast_ = same_bits(hinge(), dJointGetHingeAngle(joint));
		return;
	}
	to_body(r2_, dir2, axis2_);
	double ax1[3], ax2[3];
	rotate(r1_, axis1_, ax1);
	rotate(r2_, axis2_, ax2);
	initial_relative(q1_, ax1, ax2, qrel1_);
	initial_relative(q2_, ax2, ax1, qrel2_);
	for (int k = 0; k < 3; k++) lane_axis_[k][0] = axis1_[k], lane_axis_[k][1] = axis2_[k];
	for (int k = 0; k < 4; k++) lane_qrel_[k][0] = qrel1_[k], lane_qrel_[k][1] = qrel2_[k];
	// A check that these are the joint's constants: the angles agree now.
	fast_ = true;
	double a1, a2;
	universal(&a1, &a2);
	fast_ = same_bits(a1, dJointGetUniversalAngle1(joint)) && same_bits(a2, dJointGetUniversalAngle2(joint));
}

// ODE reports the Euler angles it found at the start of the last step;
// these are read from the bodies as they are now, from the axes and
// reference vectors ODE's Euler mode takes: axis 0 and the first reference
// (axis 2 at the start) in the first body, axis 2 and the second (axis 0 at
// the start) in the second.
JointAngles JointAngles::ball(dBodyID b1, dBodyID b2, const double* dir0, const double* dir2) {
	JointAngles j;
	j.r1_ = b1 ? dBodyGetRotation(b1) : nullptr;
	j.r2_ = b2 ? dBodyGetRotation(b2) : nullptr;
	in_frame(j.r1_, dir0, j.axis1_);
	in_frame(j.r1_, dir2, j.ref1_);
	in_frame(j.r2_, dir2, j.axis2_);
	in_frame(j.r2_, dir0, j.ref2_);
	return j;
}

// The operands of the three angles' atan2s (each angle minus its atan2),
// into y[k] and x[k] for the angles asked for (ask[k]).
void JointAngles::euler_operands(const bool* ask, double* y, double* x) const {
	double ax0[3], ax2[3], ax1[3], ref1[3], ref2[3], q[3];
	to_world(r1_, axis1_, ax0);
	to_world(r2_, axis2_, ax2);
	to_world(r1_, ref1_, ref1);
	to_world(r2_, ref2_, ref2);
	cross3(ax2, ax0, ax1);
	double n = std::sqrt(dot3(ax1, ax1));
	if (n > 0)
		for (double& v : ax1) v /= n;
	if (ask[0]) {
		cross3(ax0, ref1, q);
		y[0] = dot3(ax2, q), x[0] = dot3(ax2, ref1);
	}
	if (ask[1]) {
		cross3(ax0, ax1, q);
		y[1] = dot3(ax2, ax0), x[1] = dot3(ax2, q);
	}
	if (ask[2]) {
		cross3(ax1, ax2, q);
		y[2] = dot3(ref2, ax1), x[2] = dot3(ref2, q);
	}
}

void JointAngles::euler(double* angle0, double* angle1, double* angle2) const {
	double* out[3] = {angle0, angle1, angle2};
	const bool ask[3] = {angle0 != nullptr, angle1 != nullptr, angle2 != nullptr};
	double y[3], x[3];
	euler_operands(ask, y, x);
	for (int k = 0; k < 3; k++)
		if (ask[k]) *out[k] = -std::atan2(y[k], x[k]);
}

void JointAngles::euler(AngleBatch& batch, double* angle0, double* angle1, double* angle2) const {
	double* out[3] = {angle0, angle1, angle2};
	const bool ask[3] = {angle0 != nullptr, angle1 != nullptr, angle2 != nullptr};
	double y[3], x[3];
	euler_operands(ask, y, x);
	for (int k = 0; k < 3; k++)
		if (ask[k]) batch.add(y[k], x[k], out[k], AngleBatch::Negated);
}

double JointAngles::hinge() const {
	if (!fast_) return dJointGetHingeAngle(joint_);
	double qq[4], qrel[4];
	qmul1(qq, q1_, q2_);
	qmul2(qrel, qq, qrel1_);
	return angle_about(qrel, axis1_);
}

// getAngle1 and getAngle2 of ODE's universal joint, from the joint's axes
// in the world: the cross frame from axis 1 and axis 2 (for angle 2 from
// axis 2 and axis 1), relative to the body and its frame at attachment.
double JointAngles::universal_angle(int axis, const double* ax1, const double* ax2) const {
	double cross[4], qq[4], qrel[4];
	if (axis == 0) {
		if (!frame_quaternion(ax1, ax2, cross)) return dJointGetUniversalAngle1(joint_);
		qmul1(qq, q1_, cross);
		qmul2(qrel, qq, qrel1_);
		return angle_about(qrel, axis1_);
	}
	if (!frame_quaternion(ax2, ax1, cross)) return dJointGetUniversalAngle2(joint_);
	qmul1(qq, q2_, cross);
	qmul2(qrel, qq, qrel2_);
	return -angle_about(qrel, axis2_);
}

// Both angles at once, each in a lane (universal_angle's operations for
// axis 0 in lane 0, for axis 1 in lane 1); false where a cross frame
// vanishes.
bool JointAngles::universal_pair(const double* ax1, const double* ax2, double* angle1, double* angle2) const {
#if defined(__SSE2__)
	const V a[3] = {lanes(ax1[0], ax2[0]), lanes(ax1[1], ax2[1]), lanes(ax1[2], ax2[2])};
	const V b[3] = {_mm_shuffle_pd(a[0], a[0], 1), _mm_shuffle_pd(a[1], a[1], 1), _mm_shuffle_pd(a[2], a[2], 1)};
	V cross[1][4], qq[4], qrel[4];
	if (!frame_quaternions<1>(&a, &b, cross)) return false;
	const V body[4] = {lanes(q1_[0], q2_[0]), lanes(q1_[1], q2_[1]), lanes(q1_[2], q2_[2]), lanes(q1_[3], q2_[3])};
	const V attach[4] = {load(lane_qrel_[0]), load(lane_qrel_[1]), load(lane_qrel_[2]), load(lane_qrel_[3])};
	const V axis[3] = {load(lane_axis_[0]), load(lane_axis_[1]), load(lane_axis_[2])};
	qmul1_2(qq, body, cross[0]);
	qmul2_2(qrel, qq, attach);
	// The second angle is the hinge angle negated: lane 1's negation undone.
	const V v = about_angle2(about_atan2(qrel, axis), lanes(0.0, -0.0));
	store_lanes(v, angle1, angle2);
	return true;
#else
	return false;
#endif
}

#if defined(__SSE2__)
// universal_pair's first operands: the joint's axes in the world as lanes,
// rotate(r1_, axis1_) in lane 0 and rotate(r2_, axis2_) in lane 1.
inline void JointAngles::universal_axes(__m128d* a) const {
#pragma GCC unroll 3
	for (int i = 0; i < 3; i++) {
		const double *p = r1_ + 4 * i, *q = r2_ + 4 * i;
		a[i] = add(add(mul(lanes(p[0], q[0]), load(lane_axis_[0])), mul(lanes(p[1], q[1]), load(lane_axis_[1]))),
		           mul(lanes(p[2], q[2]), load(lane_axis_[2])));
	}
}

// And from the cross frame on (qmul1, qmul2, about_operands): the operands
// of its atan2s.  The bodies' quaternions and the constants are loaded
// here, where they are used, rather than held in registers beside the
// other joint's values.
inline void JointAngles::universal_atan2_operands(const __m128d* cross, __m128d* y, __m128d* x) const {
	V body[4], attach[4], axis[3], qq[4], qrel[4];
#pragma GCC unroll 4
	for (int k = 0; k < 4; k++) body[k] = lanes(q1_[k], q2_[k]), attach[k] = load(lane_qrel_[k]);
#pragma GCC unroll 3
	for (int k = 0; k < 3; k++) axis[k] = load(lane_axis_[k]);
	qmul1_2(qq, body, cross);
	qmul2_2(qrel, qq, attach);
	about_operands2(qrel, axis, y, x);
}
#endif

#if defined(__SSE2__)
// The cross frames of universal joints j and k, stage by stage, j's then
// k's: the two chains of square roots and divisions close enough together
// in the instruction stream to overlap (one joint's whole chain before the
// other's overlaps much less).  False where one vanishes.
__attribute__((always_inline)) inline bool JointAngles::cross_frames_two(const JointAngles& j, const JointAngles& k,
                                                                        __m128d cross[2][4]) {
	V a[2][3], b[2][3];
	j.universal_axes(a[0]);
	k.universal_axes(a[1]);
#pragma GCC unroll 2
	for (int l = 0; l < 2; l++)
#pragma GCC unroll 3
		for (int i = 0; i < 3; i++) b[l][i] = _mm_shuffle_pd(a[l][i], a[l][i], 1);
	return frame_quaternions<2>(a, b, cross);
}
#endif

// universal_pair of two joints at once, j's lanes in one register and k's
// in the other; false where a cross frame vanishes.
bool JointAngles::universal_two(const JointAngles& j, const JointAngles& k, double* const out[4]) {
#if defined(__SSE2__)
	V cross[2][4];
	if (!cross_frames_two(j, k, cross)) return false;
	V y[2], x[2];
	j.universal_atan2_operands(cross[0], &y[0], &x[0]);
	k.universal_atan2_operands(cross[1], &y[1], &x[1]);
	const gp::Pair ys[2] = {gp::Pair(y[0]), gp::Pair(y[1])}, xs[2] = {gp::Pair(x[0]), gp::Pair(x[1])};
	gp::Pair t[2];
	gp::atan2_4(ys, xs, t);
	// The second angle is the hinge angle negated: lane 1's negation undone.
	const V signs = lanes(0.0, -0.0);
#pragma GCC unroll 2
	for (int l = 0; l < 2; l++) {
		const V v = about_angle2(V(t[l]), signs);
		store_lanes(v, out[2 * l], out[2 * l + 1]);
	}
	return true;
#else
	return false;
#endif
}

void JointAngles::universal_lanes(double* angle1, double* angle2) const {
	if (!fast_) {
		universal(angle1, angle2);
		return;
	}
	double ax1[3], ax2[3];
	rotate(r1_, axis1_, ax1);
	rotate(r2_, axis2_, ax2);
	if (universal_pair(ax1, ax2, angle1, angle2)) return;
	// Each angle on its own, and ODE's getter for one whose frame vanishes.
	if (angle1) *angle1 = universal_angle(0, ax1, ax2);
	if (angle2) *angle2 = universal_angle(1, ax1, ax2);
}

void JointAngles::universal(double* angle1, double* angle2) const {
	if (!fast_) {
		if (angle1) *angle1 = dJointGetUniversalAngle1(joint_);
		if (angle2) *angle2 = dJointGetUniversalAngle2(joint_);
		return;
	}
	// The axes in the world, once for both angles (getAxes).
	double ax1[3], ax2[3];
	rotate(r1_, axis1_, ax1);
	rotate(r2_, axis2_, ax2);
	if (angle1) *angle1 = universal_angle(0, ax1, ax2);
	if (angle2) *angle2 = universal_angle(1, ax1, ax2);
}

double JointAngles::ode_rate(int axis) const {
	if (!universal_) return dJointGetHingeAngleRate(joint_);
	return axis == 0 ? dJointGetUniversalAngle1Rate(joint_) : dJointGetUniversalAngle2Rate(joint_);
}

// The atan2s of the batch at once, then each angle finished as its getter
// finishes it.
void AngleBatch::run_all() {
	const size_t n = out_.size();
	a_.resize(n);
	gp::atan2_batch(y_.data(), x_.data(), a_.data(), n);
	for (size_t i = 0; i < n; i++) {
		const double a = a_[i];
		*out_[i] = finish_[i] == Negated ? -a : a;
	}
	clear();
}

HingePair::HingePair(const JointAngles& a, const JointAngles& b) {
	const JointAngles* h[2] = {&a, &b};
	for (int l = 0; l < 2; l++) {
		q1_[l] = h[l]->q1_, q2_[l] = h[l]->q2_;
		for (int k = 0; k < 4; k++) qrel_[k][l] = h[l]->qrel1_[k];
		for (int k = 0; k < 3; k++) axis_[k][l] = h[l]->axis1_[k];
	}
}

#if defined(__SSE2__)
// angles()' operands: the bodies' quaternions and the constants, as lanes.
inline void HingePair::operands(__m128d* body1, __m128d* body2, __m128d* attach, __m128d* axis) const {
#pragma GCC unroll 4
	for (int k = 0; k < 4; k++) {
		body1[k] = lanes(q1_[0][k], q1_[1][k]), body2[k] = lanes(q2_[0][k], q2_[1][k]);
		attach[k] = load(qrel_[k]);
	}
#pragma GCC unroll 3
	for (int k = 0; k < 3; k++) axis[k] = load(axis_[k]);
}
#endif

#if defined(__SSE2__)
// angles() up to its atan2: the operands y and x of each lane's.
inline void HingePair::atan2_operands(__m128d* y, __m128d* x) const {
	V body1[4], body2[4], attach[4], axis[3], qq[4], qrel[4];
	operands(body1, body2, attach, axis);
	qmul1_2(qq, body1, body2);
	qmul2_2(qrel, qq, attach);
	about_operands2(qrel, axis, y, x);
}
#endif

void HingePair::angles_two(const HingePair& p, const HingePair& q, double* const out[4]) {
#if defined(__SSE2__)
	V y[2], x[2];
	p.atan2_operands(&y[0], &x[0]);
	q.atan2_operands(&y[1], &x[1]);
	const gp::Pair ys[2] = {gp::Pair(y[0]), gp::Pair(y[1])}, xs[2] = {gp::Pair(x[0]), gp::Pair(x[1])};
	gp::Pair t[2];
	gp::atan2_4(ys, xs, t);
#pragma GCC unroll 2
	for (int l = 0; l < 2; l++) {
		const V v = about_angle2(V(t[l]), _mm_setzero_pd());
		store_lanes(v, out[2 * l], out[2 * l + 1]);
	}
#else
	p.angles(out[0], out[1]);
	q.angles(out[2], out[3]);
#endif
}

bool JointAngles::universals_and_hinges(const JointAngles& j, const JointAngles& k, const HingePair& p, const HingePair& q,
                                        double* const out[8], Lanes lanes) {
#if defined(__x86_64__)
	// Checked every call (a load and a branch): the step loop runs this once a step.
	if (lanes == Four || (lanes == Best && gp::have_avx())) return universals_and_hinges_four(j, k, p, q, out);
#endif
	return universals_and_hinges_two(j, k, p, q, out);
}

bool JointAngles::universals_and_hinges_two(const JointAngles& j, const JointAngles& k, const HingePair& p, const HingePair& q,
                                            double* const out[8]) {
#if defined(__SSE2__)
	// The universal joints' cross frames first, the longest chains; the
	// hinges' operands while those wait; then all eight atan2s at once.
	V cross[2][4];
	if (!cross_frames_two(j, k, cross)) return false;
	V y[4], x[4];
	p.atan2_operands(&y[2], &x[2]);
	q.atan2_operands(&y[3], &x[3]);
	j.universal_atan2_operands(cross[0], &y[0], &x[0]);
	k.universal_atan2_operands(cross[1], &y[1], &x[1]);
	gp::Pair ys[4], xs[4], t[4];
#pragma GCC unroll 4
	for (int l = 0; l < 4; l++) ys[l] = gp::Pair(y[l]), xs[l] = gp::Pair(x[l]);
	gp::atan2_8(ys, xs, t);
	// A universal joint's second angle is the hinge angle negated: lane 1's
	// negation undone.
	const V signs[4] = {lanes(0.0, -0.0), lanes(0.0, -0.0), _mm_setzero_pd(), _mm_setzero_pd()};
#pragma GCC unroll 4
	for (int l = 0; l < 4; l++) {
		const V v = about_angle2(V(t[l]), signs[l]);
		store_lanes(v, out[2 * l], out[2 * l + 1]);
	}
	return true;
#else
	return false;
#endif
}

#if defined(__x86_64__)
// universals_and_hinges_two's operations in four lanes: (j's angle 1, j's
// angle 2, k's angle 1, k's angle 2) in one register, (p's two, q's two) in
// another.  A universal joint's axes in the world (universal_axes), its
// cross frames, and its relative rotations and the hinges' (qmul1, qmul2)
// take half the instructions two registers' lanes did.
__attribute__((target("avx"))) bool JointAngles::universals_and_hinges_four(const JointAngles& j, const JointAngles& k,
                                                                          const HingePair& p, const HingePair& q,
                                                                          double* const out[8]) {
	// The axes: row i of each lane's rotation dotted with its axis.
	Q axis[3], a[3], b[3], row[3];
#pragma GCC unroll 3
	for (int c = 0; c < 3; c++) axis[c] = quad(j.lane_axis_[c], k.lane_axis_[c]);
#pragma GCC unroll 3
	for (int i = 0; i < 3; i++) {
		transpose(j.r1_ + 4 * i, j.r2_ + 4 * i, k.r1_ + 4 * i, k.r2_ + 4 * i, row, 3);
		a[i] = add(add(mul(row[0], axis[0]), mul(row[1], axis[1])), mul(row[2], axis[2]));
		b[i] = _mm256_permute_pd(a[i], 5);  // each joint's lanes swapped
	}
	Q cross[4];
	if (!frame_quaternion4(a, b, cross)) return false;
	Q y[2], x[2];
	{
		Q body1[4], body2[4], attach[4], axis_h[3], qq[4], qrel[4];
		transpose(p.q1_[0], p.q1_[1], q.q1_[0], q.q1_[1], body1, 4);
		transpose(p.q2_[0], p.q2_[1], q.q2_[0], q.q2_[1], body2, 4);
#pragma GCC unroll 4
		for (int e = 0; e < 4; e++) attach[e] = quad(p.qrel_[e], q.qrel_[e]);
#pragma GCC unroll 3
		for (int e = 0; e < 3; e++) axis_h[e] = quad(p.axis_[e], q.axis_[e]);
		qmul1_4(qq, body1, body2);
		qmul2_4(qrel, qq, attach);
		about_operands4(qrel, axis_h, &y[1], &x[1]);
	}
	{
		Q body[4], attach[4], qq[4], qrel[4];
		transpose(j.q1_, j.q2_, k.q1_, k.q2_, body, 4);
#pragma GCC unroll 4
		for (int e = 0; e < 4; e++) attach[e] = quad(j.lane_qrel_[e], k.lane_qrel_[e]);
		qmul1_4(qq, body, cross);
		qmul2_4(qrel, qq, attach);
		about_operands4(qrel, axis, &y[0], &x[0]);
	}
	const gp::Quad ys[2] = {gp::Quad(y[0]), gp::Quad(y[1])}, xs[2] = {gp::Quad(x[0]), gp::Quad(x[1])};
	gp::Quad t[2];
	gp::atan2_8_avx(ys, xs, t);
	// A universal joint's second angle is the hinge angle negated: its
	// lanes' negation undone.
	const Q signs = _mm256_set_pd(-0.0, 0.0, -0.0, 0.0);
	store_quad(about_angle4(Q(t[0]), signs), out);
	store_quad(about_angle4(Q(t[1]), _mm256_setzero_pd()), out + 4);
	return true;
}
#endif

// hinge() in each lane: qmul1, qmul2, about_operands, the atan2 and
// about_angle.
void HingePair::angles(double* angle_a, double* angle_b) const {
#if defined(__SSE2__)
	const V body1[4] = {lanes(q1_[0][0], q1_[1][0]), lanes(q1_[0][1], q1_[1][1]), lanes(q1_[0][2], q1_[1][2]),
	                    lanes(q1_[0][3], q1_[1][3])};
	const V body2[4] = {lanes(q2_[0][0], q2_[1][0]), lanes(q2_[0][1], q2_[1][1]), lanes(q2_[0][2], q2_[1][2]),
	                    lanes(q2_[0][3], q2_[1][3])};
	const V attach[4] = {load(qrel_[0]), load(qrel_[1]), load(qrel_[2]), load(qrel_[3])};
	const V axis[3] = {load(axis_[0]), load(axis_[1]), load(axis_[2])};
	V qq[4], qrel[4];
	qmul1_2(qq, body1, body2);
	qmul2_2(qrel, qq, attach);
	const V v = about_angle2(about_atan2(qrel, axis), _mm_setzero_pd());
	store_lanes(v, angle_a, angle_b);
#else
	double* out[2] = {angle_a, angle_b};
	for (int l = 0; l < 2; l++) {
		if (!out[l]) continue;
		const double qrel1[4] = {qrel_[0][l], qrel_[1][l], qrel_[2][l], qrel_[3][l]};
		const double axis[3] = {axis_[0][l], axis_[1][l], axis_[2][l]};
		double qq[4], qrel[4];
		qmul1(qq, q1_[l], q2_[l]);
		qmul2(qrel, qq, qrel1);
		*out[l] = angle_about(qrel, axis);
	}
#endif
}

}  // namespace sim
