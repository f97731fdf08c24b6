function vds_build(libdir)
%VDS_BUILD  Builds the vds MEX functions, with Octave's mex (mkoctfile --mex) or MATLAB's mex.
%   vds_build         links the static libraries of ../build (bash scripts/build.sh build)
%   vds_build(LIBDIR) links LIBDIR/libvds.a and LIBDIR/libvds-core.a
%
%   The MEX files are written next to this file: addpath this folder to use them. The C
%   library's archives are linked in, so the MEX files need no libvds.so at run time, only the
%   system's libcjson, libgsl and libgomp (Debian: libcjson-dev libgsl-dev; see docs/octave.md).
%   From a shell, matlab/build_octave.sh builds the libraries and runs this under Octave.
  here = fileparts(mfilename('fullpath'));
  root = fileparts(here);
  if nargin < 1
    libdir = fullfile(root, 'build');
  end
  archives = {fullfile(libdir, 'libvds.a'), fullfile(libdir, 'libvds-core.a')};
  for k = 1:numel(archives)
    if exist(archives{k}, 'file') ~= 2
      error('vds:usage', ['vds_build: %s is missing: build the C library first ' ...
                          '(bash scripts/build.sh build, or matlab/build_octave.sh)'], archives{k});
    end
  end
  includes = {['-I' fullfile(root, 'include')], ['-I' fullfile(root, 'include', 'core')]};
  system_libs = {'-lcjson', '-lgsl', '-lgslcblas', '-lgomp', '-lm'};
  names = {'vds_vehicle_mex', 'vds_evaluate_mex', 'vds_optimize_mex', ...
           'vds_controller_init_mex', 'vds_controller_step_mex'};
  in_octave = exist('OCTAVE_VERSION', 'builtin') ~= 0;
  if in_octave
    % mkoctfile reads CFLAGS from the environment
    old_cflags = getenv('CFLAGS');
    setenv('CFLAGS', '-std=c11 -O2 -g -Wall -Wextra -Wshadow -Wconversion');
    cleanup = onCleanup(@() setenv('CFLAGS', old_cflags));
  end
  for k = 1:numel(names)
    sources = {fullfile(here, [names{k} '.c']), fullfile(here, 'vds_mex.c')};
    if in_octave
      mex(includes{:}, '-o', fullfile(here, [names{k} '.mex']), sources{:}, archives{:}, ...
          system_libs{:});
    else
      mex('CFLAGS=$CFLAGS -std=c11', includes{:}, '-outdir', here, '-output', names{k}, ...
          sources{:}, archives{:}, system_libs{:});
    end
  end
  fprintf('vds_build: built %d MEX functions in %s\n', numel(names), here);
end
