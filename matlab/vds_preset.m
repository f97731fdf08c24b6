function vehicle = vds_preset(name)
%VDS_PRESET  A built-in vehicle as a struct: 'paper-4x4' (default) or 'paper-4x4-ev'.
%   v = vds_preset('paper-4x4') gives the paper's 4x4 (mass 8663 kg, u_fd = 4.3, four wheels
%   FL FR RL RR). Change its fields (mu_px, r0_m, F_sum_N, ...) and pass it to
%   vds_evaluate_mex, vds_optimize_mex or vds_controller_init_mex; docs/octave.md lists them.
  if nargin < 1
    name = 'paper-4x4';
  end
  vehicle = vds_vehicle_mex(name);
end
