#!/usr/bin/env bash
# Regenerates tests/data/aarsnes_shor_synthetic.csv: the surface torque of the off-bottom
# torsional start-up of Aarsnes & Shor (2018), "Torsional vibrations with bit off bottom:
# Modeling, characterization and field data validation", J. Petrol. Sci. Eng. 163,
# from their own model code run in GNU Octave.
#
# Peer code: https://github.com/Open-Source-Drilling-Community/Aarsnes-and-Shor-Torsional-Model
# commit 67002405b46a8f70dec3f25c2211fcb9a9db23f8, files parameters_Synthetic_Case.m and
# torsionalWaveStep.m, unmodified. The driver below is MAIN.m's loop without the figures,
# on the synthetic case: MD 2500 m, parameters_Synthetic_Case(2500, mu, fRat) with
# mu = 0.3 (their f_thres, a torque per metre without g: see docs/stick-slip.md),
# fRat = 0.65 (MAIN.m), the set-point filtered to 60 rpm with a 1 s time constant
# (MAIN.m's first-order filter), PI gains 38e3 N·m·s/rad and 100e3 N·m/rad (MAIN.m),
# their viscous source term kt set to 0 (in their scheme a damping 2 kt dt_inner per
# second, which depends on the step), 60 s at dt = 0.01 s. Output every 0.1 s: time_s, motor_torque (N·m, the PI's),
# string_torque (N·m, the pipe's top cell: Jp Gp strain), top_rpm, bit_rpm.
#
# Usage: scripts/aarsnes_shor_peer.sh [PEER_CHECKOUT]   (needs octave and git)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
peer="${1:-}"
work="$(mktemp -d)"
if [[ -z "$peer" ]]; then
  git clone -q https://github.com/Open-Source-Drilling-Community/Aarsnes-and-Shor-Torsional-Model "$work/peer"
  git -C "$work/peer" checkout -q 67002405b46a8f70dec3f25c2211fcb9a9db23f8
  peer="$work/peer"
fi
cp "$peer/parameters_Synthetic_Case.m" "$peer/torsionalWaveStep.m" "$work/"
cat > "$work/driver.m" <<'OCT'
mu = 0.3; fRat = 0.65; MD = 2500;
p = parameters_Synthetic_Case(MD, mu, fRat);
p.kt = 0;  % their viscous source term off (a damping 2 kt dt per second, dt their inner step)
omega_stat = 60/60*2*pi;
p.dt = 0.01; t = 0:p.dt:60; Nt = numel(t);
Pt = p.Pp + p.Pc;
x = zeros(2*Pt+1, 1);
u.wb = 0; omega_sp = 0; II = 0;
out = fopen('peer.csv', 'w');
fprintf(out, 'time_s,motor_torque,string_torque,top_rpm,bit_rpm\n');
for k = 1:Nt
  omega_sp = omega_sp + (omega_stat - omega_sp)/(1/p.dt);
  Otd = x(2*Pt+1);
  u.tau_Motor = (omega_sp - Otd)*38e3 + II*100e3;
  II = II + p.dt*(omega_sp - Otd);
  if mod(k-1, 10) == 0
    fprintf(out, '%.2f,%.6e,%.6e,%.6e,%.6e\n', t(k), u.tau_Motor, x(1)*p.Jp*p.Gp, ...
            Otd*30/pi, x(2*Pt)*30/pi);
  end
  x = torsionalWaveStep(p, x, u);
  x = x(:);
end
fclose(out);
OCT
(cd "$work" && octave --no-gui --quiet driver.m)
mkdir -p "$here/tests/data"
cp "$work/peer.csv" "$here/tests/data/aarsnes_shor_synthetic.csv"
echo "wrote tests/data/aarsnes_shor_synthetic.csv"
