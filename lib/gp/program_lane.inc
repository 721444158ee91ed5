// One lane of the interpreter of lib/gp/program.cc, included in the two
// functions that run it (gp::run, for a whole program, and exec, for a
// branch run alone), so that gp::run pays no call of its own for it: runs
// from ip to end with start, sp, top, in and loc in scope, and leaves by
// `goto done` with the value in top and sp past what was pushed.
// Not a header: no include guard, included only inside a function.
	// Threaded dispatch (GCC's labels as values): one indirect jump each.
	GP_PROGRAM_JUMP_TABLE(jump);
#define NEXT                            \
	do {                                \
		if (++ip == end) goto done;     \
		goto* jump[ip->code];           \
	} while (0)
	goto* jump[ip->code];
l_push_const: *sp++ = top, top = ip->value; NEXT;
l_push_input: *sp++ = top, top = in[ip->index]; NEXT;
l_push_local: *sp++ = top, top = loc[ip->index]; NEXT;
l_store: loc[ip->index] = top, top = *--sp; NEXT;
l_native: {
	uint32_t k = ip->target;
	double values[256];
	if (k == 0) {
		*sp++ = top;
	} else {
		values[0] = top;
		for (uint32_t j = 1; j < k; j++) values[j] = sp[-ptrdiff_t(j)];
		sp -= k - 1;
	}
	NativeFn fn;
	std::memcpy(&fn, &ip->value, sizeof fn);
	top = fn(values, values + ip->index);
	NEXT;
}
l_sin: top = std::sin(top); NEXT;
l_cos: top = std::cos(top); NEXT;
#define JUMP                          \
	do {                              \
		ip = start + ip->target;      \
		if (ip == end) goto done;     \
		goto* jump[ip->code];         \
	} while (0)
l_branch: {
	double condition = top;
	top = *--sp;
	if (condition < 0) NEXT;  // the then branch follows
	JUMP;
}
l_jump: JUMP;
l_branch_i: if (in[ip->index] < 0) NEXT; JUMP;
l_wave: top = std::sin(ip->value * (top + in[ip->index])); NEXT;
#define GP_HANDLERS(name, expr)                                          \
	l_##name : { double a = top, b = *--sp; top = expr; NEXT; }          \
	l_##name##_fk : { double a = ip->value, b = top; top = expr; NEXT; } \
	l_##name##_fi : { double a = in[ip->index], b = top; top = expr; NEXT; } \
	l_##name##_sk : { double a = top, b = ip->value; top = expr; NEXT; } \
	l_##name##_si : { double a = top, b = in[ip->index]; top = expr; NEXT; } \
	l_##name##_fl : { double a = loc[ip->index], b = top; top = expr; NEXT; } \
	l_##name##_sl : { double a = top, b = loc[ip->index]; top = expr; NEXT; } \
	l_##name##_ii : { *sp++ = top; double a = in[ip->index], b = in[ip->target]; top = expr; NEXT; } \
	l_##name##_ik : { *sp++ = top; double a = in[ip->index], b = ip->value; top = expr; NEXT; } \
	l_##name##_ki : { *sp++ = top; double a = ip->value, b = in[ip->index]; top = expr; NEXT; }
	GP_BINARY(GP_HANDLERS)
#undef GP_HANDLERS
#undef JUMP
#undef NEXT
