function failed = vds_test()
%VDS_TEST  Tests of the vds MEX functions against the vds program's JSON output.
%   failed = vds_test() runs every check and prints "N passed, M failed". The vds program is
%   the one in the environment variable VDS_CLI (scripts/octave_test.sh sets it); it is run
%   with fixed arguments and its path never enters a command line as text ("$VDS_CLI").
%   Numbers are compared as the program prints them (cJSON: 15 significant digits when they
%   read back within DBL_EPSILON, else 17): equal, or one unit in the last place apart.
  here = fileparts(mfilename('fullpath'));
  addpath(fileparts(here));
  if isempty(getenv('VDS_CLI'))
    error('vds:usage', 'vds_test: set VDS_CLI to the vds program (scripts/octave_test.sh)');
  end
  old_dir = cd(fileparts(fileparts(here)));  % the repository: data/ is relative to it
  restore = onCleanup(@() cd(old_dir));
  t = struct('passed', 0, 'failed', 0);
  t = test_evaluate(t);
  t = test_vehicle_structs(t);
  t = test_optimize(t);
  t = test_physical_outcomes(t);
  t = test_controller(t);
  t = test_errors(t);
  t = test_example(t, here);
  fprintf('%d passed, %d failed\n', t.passed, t.failed);
  failed = t.failed;
end

% --- helpers -----------------------------------------------------------------------------

function t = check(t, ok, what)
  if ok
    t.passed = t.passed + 1;
  else
    t.failed = t.failed + 1;
    fprintf('FAILED: %s\n', what);
  end
end

function ok = same(a, b)
  % a equals the number the vds program printed as b
  if isempty(a) || isempty(b)
    ok = isempty(a) && isempty(b);
    return;
  end
  a = double(a(:)); b = double(b(:));
  ok = numel(a) == numel(b) && all(a == b | abs(a - b) <= max(abs(a), abs(b)) * eps);
end

function [j, rc] = cli(args, expect)
  % runs "$VDS_CLI" args (fixed words) and decodes its JSON
  [rc, out] = system(['"$VDS_CLI" ' args ' 2>/dev/null']);
  if nargin < 2
    expect = 0;
  end
  if rc ~= expect
    error('vds_test:cli', 'vds %s: exit %d, expected %d', args, rc, expect);
  end
  j = jsondecode(out);
end

function x = wheel_values(j, key)
  x = arrayfun(@(w) w.(key), j.wheels).';
end

function [ok, id] = raises(f, id_expected)
  % calls f; ok if it raises the error id_expected
  id = '';
  try
    f();
  catch e
    id = e.identifier;
  end
  ok = strcmp(id, id_expected);
end

% --- tests -------------------------------------------------------------------------------

function t = test_evaluate(t)
  r = vds_evaluate_mex('paper-4x4', [4.3 4.3 4.3 4.3]);
  j = cli('eval --preset paper-4x4 --ratios 4.3,4.3,4.3,4.3 --json');
  t = check(t, r.eta_vmp == j.eta_vmp, 'eval: eta_vmp equals the CLI value exactly');
  t = check(t, abs(r.eta_vmp - 0.917142718091) < 1e-12, 'eval: eta_vmp = 0.917142718091');
  keys = {'r_a0_m', 'r_a0_m'; 'V_a_m_s', 'V_a_m_s'; 'V_a_star_m_s', 'V_a_star_m_s'; 's_da', 's_da'; ...
          'V_x_m_s', 'V_x_m_s'; 'eta_vmp_eq30', 'eta_vmp_eq30'; 's_dv', 's_dv'; 'residual_N', 'residual_N'};
  for k = 1:rows(keys)
    t = check(t, same(r.(keys{k, 1}), j.(keys{k, 2})), ['eval: ' keys{k, 1}]);
  end
  wk = {'u', 'u'; 'm_H', 'm_H'; 's', 's'; 'F_x_N', 'F_x_N'; 'torque_N_m', 'torque_N_m'; ...
        'omega_rad_s', 'omega_rad_s'; 'V_t_m_s', 'V_t_m_s'};
  for k = 1:rows(wk)
    t = check(t, same(r.(wk{k, 1}), wheel_values(j, wk{k, 2})), ['eval: per wheel ' wk{k, 1}]);
  end
  % a vehicle file with six wheels and uneven ratios
  v = vds_load_vehicle('data/example-6x6.json');
  u = v.u_fd * (0.9 + 0.05 * (0:5));
  r = vds_evaluate_mex(v, u);
  j = cli(['eval --vehicle data/example-6x6.json --ratios ' strjoin(arrayfun(@(x) sprintf('%.17g', x), u, 'UniformOutput', false), ',') ' --json']);
  t = check(t, same(r.eta_vmp, j.eta_vmp) && same(r.F_x_N, wheel_values(j, 'F_x_N')), ...
            'eval: example-6x6.json equals the CLI');
  t = check(t, abs(sum(r.F_x_N) - v.F_sum_N) <= 1e-9 * abs(v.F_sum_N), 'eval: sum F_x = F_sum (Eq. 26)');
end

function t = test_vehicle_structs(t)
  v = vds_preset('paper-4x4');
  t = check(t, strcmp(v.name, 'paper-4x4') && v.n_wheels == 4 && isequal(v.axle, [1 1 2 2]), ...
            'vehicle: the preset paper-4x4');
  t = check(t, isequal(v.wheel_names, {'FL', 'FR', 'RL', 'RR'}) && all(isinf(v.T_max_N_m)), ...
            'vehicle: names, no motor limits');
  t = check(t, isequal(vds_vehicle_mex(v), v), 'vehicle: a struct reads back unchanged');
  f = vds_load_vehicle('data/paper-4x4.json');
  t = check(t, isequal(f, v), 'vehicle: data/paper-4x4.json is the preset');
  ev = vds_preset('paper-4x4-ev');
  t = check(t, all(isfinite(ev.T_max_N_m)), 'vehicle: paper-4x4-ev has motor limits');
  % changing a field changes the result: the optimizer with --mu as the CLI gives it
  w = v;
  w.mu_px = [0.3 0.6 0.45 0.5];
  o = vds_optimize_mex(w, struct('norm', 'mean-speed'));
  j = cli('optimize --preset paper-4x4 --mu 0.3,0.6,0.45,0.5 --norm mean-speed --json');
  t = check(t, same(o.eta_vmp, j.eta_vmp) && same(o.u, wheel_values(j, 'u')), ...
            'vehicle: a changed mu_px equals the CLI --mu');
end

function t = test_optimize(t)
  cases = {struct(), ''; ...
           struct('norm', 'mean-speed'), '--norm mean-speed'; ...
           struct('norm', 'power'), '--norm power'; ...
           struct('norm', 'power', 'target', 50000), '--norm power --sum 50000'; ...
           struct('norm', 'none', 'u_max', 5), '--norm none --u-max 5'; ...
           struct('u_min', 4.2, 'u_max', 4.4), '--u-min 4.2 --u-max 4.4'; ...
           struct('no_skid', false, 'u_max', 8.6), '--allow-skid --u-max 8.6'};
  for k = 1:rows(cases)
    o = vds_optimize_mex('paper-4x4', cases{k, 1});
    j = cli(['optimize --preset paper-4x4 ' cases{k, 2} ' --json']);
    ok = same(o.eta_vmp, j.eta_vmp) && same(o.V_x_m_s, j.V_x_m_s) && same(o.u, wheel_values(j, 'u')) ...
         && same(o.torque_N_m, wheel_values(j, 'torque_N_m')) && same(o.power_W, wheel_values(j, 'power_W')) ...
         && strcmp(o.norm, j.normalization) && o.speed_bounded == j.speed_bounded;
    t = check(t, ok, ['optimize ' cases{k, 2} ' equals the CLI']);
  end
  % motor limits: the active constraints of each wheel as the CLI lists them
  o = vds_optimize_mex('paper-4x4-ev');
  j = cli('optimize --preset paper-4x4-ev --json');
  n_active = sum(cellfun(@numel, o.active));
  t = check(t, same(o.eta_vmp, j.eta_vmp) && n_active == numel(j.active_constraints), ...
            'optimize paper-4x4-ev: the active motor limits of the CLI');
  % Table 2 from the optimizer: the ratio sum of Case III over four wheels
  o = vds_optimize_mex('paper-4x4', struct('norm', 'ratio-sum', 'target', 2 * 2.1 * 4.3));
  t = check(t, abs(o.eta_vmp - 0.880) < 5e-4 && abs(o.u(1) - 4.774) < 5e-4 && abs(o.u(3) - 4.256) < 5e-4, ...
            'optimize: Table 2 (0.880 at 4.774, 4.256)');
end

function t = test_physical_outcomes(t)
  v = vds_preset('paper-4x4');
  v.mu_px = 0.1 * ones(1, 4);  % mu sum R_z = 4225 N < F_sum = 13828 N
  t = check(t, raises(@() vds_evaluate_mex(v, 4.3 * ones(1, 4)), 'vds:immobilized'), ...
            'evaluate: immobilized raises vds:immobilized');
  [r, s] = vds_evaluate_mex(v, 4.3 * ones(1, 4));
  t = check(t, strcmp(s, 'immobilized') && ~isfield(r, 'eta_vmp') && isfield(r, 'r_a0_m'), ...
            'evaluate: with the status asked for, the kinematic part and the status');
  [r, s] = vds_optimize_mex(v);
  [~, rc] = cli('optimize --preset paper-4x4 --mu 0.1,0.1,0.1,0.1 --json', 3);
  t = check(t, strcmp(s, 'immobilized') && strcmp(r.status, 'immobilized') && rc == 3, ...
            'optimize: immobilized as the CLI (exit 3)');
  [~, s] = vds_optimize_mex('paper-4x4', struct('norm', 'ratio-sum', 'target', 100));
  t = check(t, strcmp(s, 'infeasible'), 'optimize: a ratio sum the bounds cannot meet is infeasible');
end

function t = test_controller(t)
  v = vds_preset('paper-4x4');
  state = vds_controller_init_mex(v, struct('norm', 'ratio-sum'));
  t = check(t, isa(state, 'uint8') && columns(state) == 1, 'controller: the state is a uint8 column');
  [out, state1] = vds_controller_step_mex(state);
  o = vds_optimize_mex(v, struct('norm', 'ratio-sum'));
  t = check(t, strcmp(out.status, 'ok') && ~out.held && max(abs(out.u - o.u) ./ o.u) < 1e-12 ...
            && abs(out.eta_vmp - o.eta_vmp) < 1e-13, 'controller: a step is the optimizer');
  % a value, not a handle: the same state and input give the same step
  [again, ~] = vds_controller_step_mex(state);
  t = check(t, isequal(again, out), 'controller: the same state gives the same step');
  % per-step power budget: the open differentials' power in the step's conditions
  sp = vds_controller_init_mex(v);
  mu = [0.35 0.6 0.45 0.5];
  [out, ~] = vds_controller_step_mex(sp, struct('mu_px', mu, 'F_sum_N', 12000));
  w = v; w.mu_px = mu; w.F_sum_N = 12000;
  o = vds_optimize_mex(w, struct('norm', 'power'));
  t = check(t, max(abs(out.u - o.u) ./ o.u) < 1e-10 && abs(out.power_ref_W - o.target) <= 1e-9 * o.target, ...
            'controller: the power budget follows the step');
  % bad inputs hold the last valid commands
  [bad, state2] = vds_controller_step_mex(state1, struct('mu_px', [0.5 0.5 NaN 0.5]));
  [good, ~] = vds_controller_step_mex(state1);
  t = check(t, strcmp(bad.status, 'invalid') && bad.held && bad.rejected == 1 && isequal(bad.u, good.u), ...
            'controller: NaN is rejected, the commands held');
  [bad, ~] = vds_controller_step_mex(state2, struct('F_sum_N', 60000));
  t = check(t, strcmp(bad.status, 'immobilized') && bad.held && bad.rejected == 2, ...
            'controller: an immobilized step is held');
  first = vds_controller_step_mex(state, struct('omega0_rad_s', -1));
  t = check(t, first.held && all(first.u == 4.3) && all(first.torque_N_m == 0) && isempty(first.state), ...
            'controller: before a valid step, the conventional output');
  % a changed or foreign state is refused
  broken = state1; broken(40) = bitxor(broken(40), uint8(1));
  t = check(t, raises(@() vds_controller_step_mex(broken), 'vds:invalid'), 'controller: a changed state');
  t = check(t, raises(@() vds_controller_step_mex(uint8(1:10)), 'vds:invalid'), 'controller: a foreign array');
  t = check(t, raises(@() vds_controller_step_mex(double(state1)), 'vds:invalid'), 'controller: not uint8');
  t = check(t, raises(@() vds_controller_step_mex(state1, struct('mu_px', [0.5 0.5])), 'vds:invalid'), ...
            'controller: a wrong input length');
  t = check(t, raises(@() vds_controller_step_mex(state1, struct('mu', 0.5)), 'vds:invalid_configuration'), ...
            'controller: an unknown input field');
end

function t = test_errors(t)
  t = check(t, raises(@() vds_evaluate_mex('paper-4x4'), 'vds:usage'), 'errors: too few arguments');
  t = check(t, raises(@() vds_evaluate_mex('paper-4x4', [4.3 4.3 4.3]), 'vds:invalid'), 'errors: 3 ratios');
  t = check(t, raises(@() vds_evaluate_mex('paper-4x4', [4.3 4.3 -1 4.3]), 'vds:invalid'), 'errors: ratio < 0');
  t = check(t, raises(@() vds_evaluate_mex('paper-4x4', [4.3 4.3 NaN 4.3]), 'vds:invalid'), 'errors: ratio NaN');
  t = check(t, raises(@() vds_evaluate_mex('paper-9x9', 4.3 * ones(1, 4)), 'vds:unknown_name'), 'errors: preset');
  t = check(t, raises(@() vds_evaluate_mex(42, 4.3 * ones(1, 4)), 'vds:invalid'), 'errors: vehicle 42');
  t = check(t, raises(@() vds_load_vehicle('/nonexistent/x.json'), 'vds:io_error'), 'errors: missing file');
  bad = [tempname() '.json'];
  fid = fopen(bad, 'w'); fprintf(fid, '{"name": "x", "mass_kg": 1000,\n "u_fd": }'); fclose(fid);
  msg = '';
  try
    vds_load_vehicle(bad);
  catch e
    msg = e.message; id = e.identifier;
  end
  delete(bad);
  t = check(t, strcmp(id, 'vds:invalid_input') && ~isempty(strfind(msg, 'line 2')), 'errors: invalid JSON');
  v = vds_preset();
  v.mu_px(3) = -0.6;
  msg = '';
  try
    vds_evaluate_mex(v, 4.3 * ones(1, 4));
  catch e
    msg = e.message;
  end
  t = check(t, ~isempty(strfind(msg, 'wheels[2].mu_px')) && ~isempty(strfind(msg, '-0.6')) ...
            && ~isempty(strfind(msg, 'allowed')), 'errors: a struct value out of range names it');
  v = vds_preset(); v.colour = 'red';
  t = check(t, raises(@() vds_evaluate_mex(v, 4.3 * ones(1, 4)), 'vds:invalid_configuration'), ...
            'errors: an unknown vehicle field');
  v = vds_preset(); v = rmfield(v, 'k');
  t = check(t, raises(@() vds_evaluate_mex(v, 4.3 * ones(1, 4)), 'vds:invalid_input'), 'errors: a missing field');
  t = check(t, raises(@() vds_optimize_mex('paper-4x4', struct('nrom', 1)), 'vds:invalid_configuration'), ...
            'errors: an unknown option');
  t = check(t, raises(@() vds_optimize_mex('paper-4x4', struct('norm', 'none', 'target', 1)), ...
                      'vds:invalid_configuration'), 'errors: a target with norm none');
  t = check(t, raises(@() vds_optimize_mex('paper-4x4', struct('u_min', 5, 'u_max', 4)), ...
                      'vds:invalid_configuration'), 'errors: u_max below u_min');
  % input is data: a name a shell would run is refused by the reader, nothing runs
  marker = tempname();
  v = vds_preset(); v.name = ['$(touch ' marker ')'];
  t = check(t, raises(@() vds_evaluate_mex(v, 4.3 * ones(1, 4)), 'vds:invalid_input') && ~exist(marker, 'file'), ...
            'errors: input is data, never run');
end

function t = test_example(t, here)
  out = evalc('run(fullfile(fileparts(here), ''examples'', ''vds_example.m''))');
  t = check(t, ~isempty(strfind(out, 'vds_optimize_mex: eta_vmp = 0.879812 at u = [ 4.773896 4.773896 4.256104 4.256104]')), ...
            'example: Table 2 from the optimizer');
  t = check(t, numel(strfind(out, ' ok')) == 12, 'example: 12 controller steps');
end
