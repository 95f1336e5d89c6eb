function test_toolbox(binary, dir)
%TEST_TOOLBOX  The MATLAB/Octave toolbox (apps/matlab/) on real runs of the binary (CTest octave.Toolbox).
%
%   The run's results.mat against what the same run wrote for everyone
%   else: metrics.json (J2 equal to the last bit: both are the same double),
%   timeseries.csv (its 10 significant digits), J2 recomputed here from the
%   MAT-file's series by its definition (docs/MODEL.md section 9), the
%   config struct against the options given; a two-case sweep's results.mat
%   against each case's metrics.json; a bad key is an error naming it;
%   README's MATLAB block from a directory outside the checkout (the
%   toolbox `vrths --version` names), and vrths_plot_example without a
%   display.

  if exist(dir, 'dir') == 7
    confirm_recursive_rmdir(false);
    rmdir(dir, 's');
  end
  mkdir(dir);
  % The toolbox `vrths --version` names (BIN/../share/vrths/matlab).
  [status, version] = system(['"' binary '" --version']);
  check(status == 0, 'vrths --version');
  line = regexp(version, 'MATLAB/Octave toolbox: ([^\n]+)', 'tokens', 'once');
  check(~isempty(line), ['vrths --version names the toolbox: ' version]);
  toolbox = line{1};
  check(exist(fullfile(toolbox, 'vrths_run.m'), 'file') == 2, ['the toolbox is there: ' toolbox]);
  addpath(toolbox);
  run_dir = fullfile(dir, 'chirp');
  r = vrths_run('chirp', 'binary', binary, 'out', run_dir, 'controller', 'drc', ...
                'engine', 'reference', 'chirp.duration', 2, 'table.kp', 0.26);
  m = jsondecode(fileread(fullfile(run_dir, 'metrics.json')));
  check(strcmp(r.kind, 'run'), 'kind is run');
  check(r.metrics.J2_nrms_percent == m.J2_nrms_percent, ...
        sprintf('J2 %.17g in results.mat, %.17g in metrics.json', r.metrics.J2_nrms_percent, m.J2_nrms_percent));
  check(r.metrics.J1_delay_ms == m.J1_delay_ms && r.metrics.samples == m.samples, 'J1 and samples');
  check(strcmp(r.metrics.controller, 'drc') && r.metrics.specimen == true, 'controller and specimen');
  check(r.metrics.FEI.amplitude == m.FEI.amplitude, 'FEI.amplitude (a nested object)');

  % J2 from the series themselves: 100 sigma(x_m - x_d) / sigma(x_d).
  J2 = 100 * std(r.x_table - r.x_ref, 1) / std(r.x_ref, 1);
  check(abs(J2 - m.J2_nrms_percent) <= 1e-9 * m.J2_nrms_percent, ...
        sprintf('J2 from the MAT series %.12g against %.12g', J2, m.J2_nrms_percent));

  % Every column against timeseries.csv (written with 10 significant digits).
  csv = dlmread(fullfile(run_dir, 'timeseries.csv'), ',', 1, 0);
  header = strsplit(strtrim(fgetl_first(fullfile(run_dir, 'timeseries.csv'))), ',');
  check(isequal(header(:), r.columns(:)), 'columns are the CSV header in order');
  check(size(csv, 1) == m.samples && numel(r.t) == m.samples, 'one row per sample');
  for c = 1:numel(header)
    v = r.(header{c});
    check(iscolumn(v), [header{c} ' is a column vector']);
    check(all(abs(v - csv(:, c)) <= 5e-10 * max(abs(v)) + 1e-300), [header{c} ' against timeseries.csv']);
  end
  check(strcmp(r.units.t, 's') && strcmp(r.units.x_table, 'm') && strcmp(r.units.a_table_meas, 'm/s^2') ...
        && strcmp(r.units.p_load, 'Pa') && strcmp(r.units.F_actuator, 'N'), 'units');
  check(r.config.table_kp == 0.26 && r.config.chirp_duration == 2 && strcmp(r.config.engine, 'reference') ...
        && isequal(r.config.vehicle_masses, [514, 4223.25]), 'config');

  l = vrths_load(run_dir);
  check(isequal(l, r), 'vrths_load(dir) is what vrths_run returned');
  check(isequal(vrths_load(fullfile(run_dir, 'results.mat')), r), 'vrths_load(file)');

  % A sweep: one results.mat, a row per case.
  study = fullfile(dir, 'study.ini');
  f = fopen(study, 'w');
  fprintf(f, '[base]\nengine = reference\nchirp.duration = 1\n[axes]\ncontroller = none,drc\n[sweep]\ncommand = chirp\n');
  fclose(f);
  s = vrths_run('sweep', 'binary', binary, 'out', fullfile(dir, 'sweep'), 'study', study, 'workers', 1);
  check(strcmp(s.kind, 'sweep') && isequal(s.controller(:)', {'none', 'drc'}), 'sweep: a row per case');
  check(isequal(s.status(:)', {'ok', 'ok'}) && isequal(s.exit_code(:)', [0, 0]), 'sweep: statuses');
  for c = 1:2
    mc = jsondecode(fileread(fullfile(dir, 'sweep', 'cases', s.case_{c}, 'metrics.json')));
    check(s.J2_nrms_percent(c) == mc.J2_nrms_percent, sprintf('sweep case %d: J2 against its metrics.json', c));
  end

  % A bad key: an error that names it, and vrths_load of nothing is an error.
  try
    vrths_run('chirp', 'binary', binary, 'out', fullfile(dir, 'bad'), 'controler', 'drc');
    check(false, 'a bad key is an error');
  catch err
    check(~isempty(strfind(err.message, 'controler')), ['the error names the key: ' err.message]);
  end
  check(exist(fullfile(dir, 'bad'), 'dir') ~= 7, 'a bad key writes nothing');
  try
    vrths_load(dir);
    check(false, 'vrths_load of a directory without results.mat is an error');
  catch err
    check(~isempty(strfind(err.message, 'results.mat')), err.message);
  end
  % README's MATLAB block as it stands, in a directory of its own.
  text = fileread(fullfile(fileparts(mfilename('fullpath')), '..', '..', 'README.md'));
  first = strfind(text, sprintf('```matlab\n'));
  check(numel(first) == 1, 'README has one MATLAB block');
  block = text(first + 10:end);
  block = block(1:strfind(block, sprintf('\n```'))(1));
  % From a directory outside the checkout, the toolbox off the path: the
  % block's addpath finds it (README names the installed directory; a build
  % tree's or another prefix's is the one `vrths --version` printed).
  installed = '/usr/local/share/vrths/matlab';
  check(~isempty(strfind(block, ['addpath(''' installed ''')'])), 'README adds the installed toolbox');
  block = strrep(block, installed, toolbox);
  here = pwd();
  readme_dir = tempname();
  mkdir(readme_dir);
  rmpath(toolbox);
  check(exist('vrths_run') == 0, 'the toolbox is off the path before the block');
  cd(readme_dir);
  setenv('VRTHS', binary);
  display = getenv('DISPLAY');
  unwind_protect
    eval(block);
    mr = jsondecode(fileread(fullfile('runs', 'chirp', 'metrics.json')));
    check(r.metrics.J2_nrms_percent == mr.J2_nrms_percent && strcmp(r.metrics.controller, 'drc'), ...
          'README block: J2 of its run against metrics.json');
    % vrths_plot_example without a display: a PNG, or the message that
    % says what to install.
    setenv('DISPLAY', '');
    try
      vrths_plot_example();
      ok = true;
    catch err
      ok = false;
      check(~isempty(strfind(err.message, 'gnuplot-nox')), ['vrths_plot_example headless: ' err.message]);
      fprintf('vrths_plot_example headless: %s\n', err.message);
    end
    if ok
      f = fopen('vrths_plot_example.png', 'r');
      check(f >= 0, 'vrths_plot_example wrote vrths_plot_example.png');
      magic = fread(f, 8)';
      fclose(f);
      check(isequal(magic, [137 80 78 71 13 10 26 10]), 'vrths_plot_example.png is a PNG');
    end
  unwind_protect_cleanup
    setenv('DISPLAY', display);
    cd(here);
    confirm_recursive_rmdir(false);
    rmdir(readme_dir, 's');
  end_unwind_protect
  fprintf('octave toolbox: all checks passed\n');
end

function check(ok, what)
  if ~ok
    error('test_toolbox: FAILED: %s', what);
  end
end

function line = fgetl_first(file)
  f = fopen(file, 'r');
  line = fgetl(f);
  fclose(f);
end
