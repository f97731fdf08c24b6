% vds from Octave or MATLAB: one evaluation, the paper's Case III by a loop of evaluations,
% the optimizer, and a controller driving over a stretch of changing friction.
%   cd matlab; bash build_octave.sh      (once; MATLAB: vds_build)
%   octave-cli --no-history examples/vds_example.m
here = fileparts(mfilename('fullpath'));
addpath(fileparts(here));

v = vds_preset('paper-4x4');
u_fd = v.u_fd;

% one configuration through Eqs. (3)-(30): every wheel at the final drive ratio
r = vds_evaluate_mex(v, u_fd * ones(1, 4));
fprintf('eta_vmp at u = u_fd: %.6f (V_x = %.4f m/s, s_da = %.6f)\n', r.eta_vmp, r.V_x_m_s, r.s_da);

% Case III of Table 1: u1 swept, u2 = 2.1 u_fd - u1, on the front and rear axles
u1 = linspace(0.1, 2, 381) * u_fd;
eta = zeros(size(u1));
for j = 1:numel(u1)
  u2 = 2.1 * u_fd - u1(j);
  eta(j) = vds_evaluate_mex(v, [u1(j) u1(j) u2 u2]).eta_vmp;
end
[eta_max, j] = max(eta);
fprintf('Case III on the grid: eta_max = %.4f at u1 = %.3f, u2 = %.3f (paper, Table 2: 0.880 at 4.774, 4.256)\n', ...
        eta_max, u1(j), 2.1 * u_fd - u1(j));

% the optimizer with the same budget (sum of the four ratios = 2 (u1 + u2)) finds Table 2 exactly
o = vds_optimize_mex(v, struct('norm', 'ratio-sum', 'target', 2 * 2.1 * u_fd));
fprintf('vds_optimize_mex: eta_vmp = %.6f at u = [%s]\n', o.eta_vmp, sprintf(' %.6f', o.u));

% the controller, one call per control step: the front wheels drive onto a low-friction patch
% and off it again. With the mean-speed budget (the motors turn on average no faster than an
% open differential's) the ratios follow the friction; with the power budget they would not
% (equal power gives equal slip when k is common to the wheels).
state = vds_controller_init_mex(v, struct('norm', 'mean-speed'));
fprintf('\n step  mu front   u front   u rear    eta_vmp  status\n');
for step = 1:12
  mu_front = 0.5 - 0.25 * (step >= 4 && step <= 8);
  [out, state] = vds_controller_step_mex(state, struct('mu_px', [mu_front mu_front 0.5 0.5]));
  fprintf('%5d  %8.3f  %8.4f  %8.4f  %8.5f  %s\n', step, mu_front, out.u(1), out.u(3), ...
          out.eta_vmp, out.status);
end
