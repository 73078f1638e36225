#!/usr/bin/env python3
"""Build gne's racing/straight_n10_cold MCP symbolically with CasADi, verify it, emit C.

usage: gen.py INSTANCE.json out_DIR

Reads the instance (gne's `mcp_instance` example, N = 10), builds F over all 302 components in the file's
order, checks it against gne's f_cold / f_star, drops the 12 fixed components
(lower == upper) and generates C for F, the CSC Jacobian and F+J on the 290 free ones.
Writes into out_DIR: kkt.c, kkt.h (CasADi), data.h (bounds, start points, pattern),
verify.json (the matching evidence).
"""
import json, math, os, re, sys
import casadi as ca

N = 10  # PATH's demo mode allows 300 variables: N = 10 only


def num(s):
    if isinstance(s, str):
        return {"inf": math.inf, "-inf": -math.inf}[s]
    return float(s)


def f_cont(x, u, lf, lr):  # kinematic bicycle, straight track (curvature 0)
    v, epsi = x[0], x[1]
    beta = ca.atan(lr / (lf + lr) * ca.tan(u[1]))
    return ca.vertcat(u[0], v / lr * ca.sin(beta), v * ca.cos(epsi + beta), v * ca.sin(epsi + beta),
                      v * ca.cos(epsi + beta), v * ca.sin(epsi + beta))


def rk4(x, u, dt, lf, lr):
    f = lambda y: f_cont(y, u, lf, lr)
    k1 = f(x); k2 = f(x + dt / 2 * k1)
    k3 = f(x + dt / 2 * k2); k4 = f(x + dt * k3)
    return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def main():
    instance, out = sys.argv[1], sys.argv[2]
    d = json.load(open(instance))
    names, n_all = d["names"], d["n"]
    lo = [num(v) for v in d["lower"]]; up = [num(v) for v in d["upper"]]
    assert d["horizon"] == N and len(names) == n_all
    dt, beta_u, d_safe, lf, lr = (d[k] for k in ("dt", "beta_u", "d_safe", "l_f", "l_r"))

    zs = ca.SX.sym("z", n_all)  # all 302 components, file order
    X = [[[None] * 6 for _ in range(N + 1)] for _ in range(2)]
    U = [[[None] * 2 for _ in range(N)] for _ in range(2)]
    MU = [[[None] * 6 for _ in range(N)] for _ in range(2)]  # MU[i][k][j]: car i, x[k+1]-rk4(x[k],u[k]) output j
    SIG = [None] * N                                          # SIG[k-1]: stage k collision
    owner = [None] * n_all
    rx = re.compile(r"car\[(\d)\]\.([xu])\[(\d+)\]\[(\d)\]$")
    req = re.compile(r"Equality \{ player: (\d+), element: (\d+), output: (\d+) \}$")
    rsh = re.compile(r"Shared \{ element: (\d+), output: 0, shared_row: (\d+) \}$")
    eq_elems = {}
    for r, nm in enumerate(names):
        m = rx.match(nm)
        if m:
            i, kind, k, j = int(m[1]), m[2], int(m[3]), int(m[4])
            (X if kind == "x" else U)[i][k][j] = zs[r]; owner[r] = ("primal", i)
            continue
        m = req.match(nm)
        if m:
            p, e, o = int(m[1]), int(m[2]), int(m[3])
            eq_elems.setdefault(p, []).append(e)
            owner[r] = ("eq", p, e, o)
            continue
        m = rsh.match(nm)
        if m:
            SIG[int(m[2])] = zs[r]; owner[r] = ("sh", int(m[2]))
            continue
        raise SystemExit(f"unparsed name {nm}")
    # element numbering: per player, consecutive elements are stages k = 0..N-1
    for r, ow in enumerate(owner):
        if ow[0] == "eq":
            p, e, o = ow[1:]
            k = e - min(eq_elems[p]); assert 0 <= k < N
            MU[p][k][o] = zs[r]
    for i in range(2):
        for k in range(N + 1):
            assert all(c is not None for c in X[i][k])
    vx = [[ca.vertcat(*X[i][k]) for k in range(N + 1)] for i in range(2)]
    vu = [[ca.vertcat(*U[i][k]) for k in range(N)] for i in range(2)]
    # gne: equality residual = lhs - rhs = x[k+1] - rk4(x[k], u[k]); shared g = dist^2 - d_safe^2 >= 0
    h = [[vx[i][k + 1] - rk4(vx[i][k], vu[i][k], dt, lf, lr) for k in range(N)] for i in range(2)]
    g = [(vx[0][k][4] - vx[1][k][4]) ** 2 + (vx[0][k][5] - vx[1][k][5]) ** 2 - d_safe ** 2 for k in range(1, N + 1)]
    sig = ca.vertcat(*SIG)
    L = []
    for i in range(2):
        j = 1 - i
        cost = -vx[i][N][2] + vx[j][N][2] + beta_u / 2 * sum(ca.sumsqr(vu[i][k]) for k in range(N))
        lag = cost + sum(ca.dot(ca.vertcat(*MU[i][k]), h[i][k]) for k in range(N)) - ca.dot(sig, ca.vertcat(*g))
        L.append(lag)
    rows = []
    for r, ow in enumerate(owner):
        if ow[0] == "primal":
            rows.append(ca.gradient(L[ow[1]], zs[r]))
        elif ow[0] == "eq":
            p, e, o = ow[1:]
            rows.append(h[p][e - min(eq_elems[p])][o])
        else:
            rows.append(g[ow[1]])
    F_all = ca.vertcat(*rows)
    Ffun_all = ca.Function("F_all", [zs], [F_all])

    # --- evidence: reproduce gne's F at z_cold and z_star, every row -------------------
    ev = {}
    for tag in ("cold", "star"):
        z = d["z_" + tag]; f_ref = d["f_" + tag]
        f = Ffun_all(z).full().ravel()
        err = [abs(a - b) for a, b in zip(f, f_ref)]
        r = max(range(n_all), key=lambda q: err[q])
        ev[f"max_abs_row_err_vs_f_{tag}"] = max(err)
        ev[f"argmax_row_{tag}"] = names[r]
        ev[f"max_abs_f_{tag}"] = max(abs(v) for v in f_ref)
    # The Equality rows of f_star are not exactly 0 (round-off ~1e-11): matching them to ~1e-16
    # pins the residual's sign (x[k+1] - rk4); the flipped sign would err by 2|f| there.
    fs = d["f_star"]
    eqr = [r for r in range(n_all) if owner[r][0] == "eq"]
    ev["eq_rows_max_abs_f_star"] = max(abs(fs[r]) for r in eqr)
    f_st = Ffun_all(d["z_star"]).full().ravel()
    ev["eq_rows_err_if_sign_flipped"] = max(abs(-f_st[r] - fs[r]) for r in eqr)
    ev["eq_rows_err_with_chosen_sign"] = max(abs(f_st[r] - fs[r]) for r in eqr)
    free = [r for r in range(n_all) if lo[r] != up[r]]
    fixed = [r for r in range(n_all) if lo[r] == up[r]]
    ev["n_all"], ev["n_free"], ev["n_fixed"] = n_all, len(free), len(fixed)
    ev["fixed_names"] = [names[r] for r in fixed]
    for r in fixed:  # fixed values must equal z_cold = z_star = bound
        assert d["z_cold"][r] == lo[r] and d["z_star"][r] == lo[r]

    # --- reduced MCP over the free components, fixed ones as constants ------------------
    zf = ca.SX.sym("zf", len(free))
    zfull = [None] * n_all
    for q, r in enumerate(free):
        zfull[r] = zf[q]
    for r in fixed:
        zfull[r] = lo[r]
    zsub = ca.vertcat(*zfull)
    Fr = ca.substitute(ca.vertcat(*[F_all[r] for r in free]), zs, zsub)
    Jr = ca.jacobian(Fr, zf)
    Ffun = ca.Function("kktF", [zf], [Fr])
    Jfun = ca.Function("kktJ", [zf], [Jr])
    FJfun = ca.Function("kktFJ", [zf], [Fr, Jr])
    sp = Jr.sparsity()
    colind, rowidx = sp.colind(), sp.row()
    nnz = sp.nnz()
    ev["nnz_free"] = nnz
    ev["nnz_diag_structural"] = sum(1 for c in range(len(free)) for k in range(colind[c], colind[c + 1]) if rowidx[k] == c)

    lf = [lo[r] for r in free]; uf = [up[r] for r in free]
    zc = [d["z_cold"][r] for r in free]; zst = [d["z_star"][r] for r in free]

    def natres(z):
        f = Ffun(z).full().ravel()
        return max(abs(z[q] - min(max(z[q] - f[q], lf[q]), uf[q])) for q in range(len(z)))

    ev["natural_residual_z_star_inf"] = natres(zst)
    ev["natural_residual_z_cold_inf"] = natres(zc)
    # the reduced F equals the full F on the free rows
    fa = Ffun_all(d["z_star"]).full().ravel(); fr = Ffun(zst).full().ravel()
    ev["reduced_vs_full_max_diff"] = max(abs(fa[r] - fr[q]) for q, r in enumerate(free))
    # Jacobian check against central differences at z_cold
    import numpy as np
    Jd = np.array(ca.densify(Jfun(zc)))
    hstep = 1e-6; fd_err = 0.0
    for c in range(len(free)):
        zp = list(zc); zm = list(zc); zp[c] += hstep; zm[c] -= hstep
        col = (Ffun(zp).full().ravel() - Ffun(zm).full().ravel()) / (2 * hstep)
        fd_err = max(fd_err, float(np.max(np.abs(col - Jd[:, c]))))
    ev["jacobian_vs_central_fd_max_err_at_z_cold"] = fd_err

    os.makedirs(out, exist_ok=True)
    cg = ca.CodeGenerator("kkt.c", {"with_header": True, "casadi_int": "long long int"})
    cg.add(Ffun); cg.add(Jfun); cg.add(FJfun)
    cg.generate(out + os.sep)

    def arr(ctype, name, vals, fmt):
        body = ",".join(fmt(v) for v in vals)
        return f"static const {ctype} {name}[{len(vals)}] = {{{body}}};\n"

    def dbl(v):  # PATH reads |bounds| >= 1e20 as infinite
        if v == math.inf:
            return "1e20"
        if v == -math.inf:
            return "-1e20"
        return repr(float(v))

    with open(os.path.join(out, "data.h"), "w") as fh:
        fh.write("/* generated by gen.py from gne's instance: free components only */\n")
        fh.write(f"#define NVAR {len(free)}\n#define NNZ {nnz}\n")
        fh.write(arr("double", "LB", lf, dbl)); fh.write(arr("double", "UB", uf, dbl))
        fh.write(arr("double", "Z_COLD", zc, dbl)); fh.write(arr("double", "Z_STAR", zst, dbl))
        fh.write(arr("int", "COLIND0", list(colind), str)); fh.write(arr("int", "ROW0", list(rowidx), str))
    json.dump(ev, open(os.path.join(out, "verify.json"), "w"), indent=1)
    print(json.dumps(ev, indent=1))
    ok = ev["max_abs_row_err_vs_f_cold"] < 1e-10 and ev["max_abs_row_err_vs_f_star"] < 1e-10
    if not ok:
        sys.exit("F does not reproduce gne's f_cold/f_star to 1e-10")


if __name__ == "__main__":
    main()
