function test_seismic_toolbox(binary, dir)
%TEST_SEISMIC_TOOLBOX  The toolbox on `vrths seismic` runs (CTest octave.Seismic).
%
%   The RTHS benchmark's seismic case through vrths_run and vrths_load, on the
%   first 8 s of the shipped El Centro record: the loop (pi-lead on the
%   benchmark plant) and the ideal actuator. Its J1-J9 in results.mat against
%   metrics.json (the same doubles), J2 and J4-J9 recomputed here from the
%   MAT-file's columns by their definitions (docs/MODEL.md section 18), the
%   columns' units, and a bad record an error naming the key and the value.

  if exist(dir, 'dir') == 7
    confirm_recursive_rmdir(false);
    rmdir(dir, 's');
  end
  mkdir(dir);
  [status, version] = system(['"' binary '" --version']);
  check(status == 0, 'vrths --version');
  line = regexp(version, 'MATLAB/Octave toolbox: ([^\n]+)', 'tokens', 'once');
  check(~isempty(line), ['vrths --version names the toolbox: ' version]);
  addpath(line{1});

  % The first 8 s of El Centro (its motion starts at 5 s), unscaled.
  here = fileparts(mfilename('fullpath'));
  rows = dlmread(fullfile(here, '..', '..', 'studies', 'benchmark', 'el_centro.csv'), ',', 1, 0);
  rows = rows(rows(:, 1) <= 8, :);
  record = fullfile(dir, 'el_centro_8s.csv');
  f = fopen(record, 'w');
  fprintf(f, 't,a_g\n');
  fprintf(f, '%.17g,%.17g\n', rows');
  fclose(f);

  % The loop: the command's defaults (pi-lead, benchmark plant, spring, 4096 Hz).
  loop_dir = fullfile(dir, 'loop');
  r = vrths_run('seismic', 'binary', binary, 'out', loop_dir, 'record', 'file', 'seismic.file', record, ...
                'engine', 'reference');
  m = jsondecode(fileread(fullfile(loop_dir, 'metrics.json')));
  check(strcmp(r.kind, 'run') && strcmp(r.metrics.command, 'seismic'), 'a seismic run');
  check_criteria(r, loop_dir, 'loop');
  check(strcmp(r.metrics.seismic.actuator, 'plant') && strcmp(r.metrics.controller, 'pi-lead') ...
        && r.metrics.sample_rate_hz == 4096, 'the command''s defaults');
  check(numel(r.t) == 8 * 4096 + 1, 'one row per sample at 4096 Hz');
  for c = {'x_n_1', 'x_n_2', 'x_n_3', 'x_ref_1', 'x_ref_2', 'x_ref_3'}
    check(iscolumn(r.(c{1})) && numel(r.(c{1})) == numel(r.t) && strcmp(r.units.(c{1}), 'm'), c{1});
  end
  check(strcmp(r.units.a_g, 'm/s^2') && strcmp(r.units.f_frame, 'N'), 'units of a_g and f_frame');
  % J2 from the columns: x_m is the measured displacement, read before the A/D.
  xm = r.x_table_meas;
  J2 = 100 * std(xm - r.x_n_1, 1) / std(r.x_n_1, 1);
  check(abs(J2 - m.benchmark.J2) <= 1e-9 * m.benchmark.J2, ...
        sprintf('J2 from the MAT columns %.12g against %.12g', J2, m.benchmark.J2));
  check(isequal(vrths_load(loop_dir), r), 'vrths_load(dir) is what vrths_run returned');

  % The ideal actuator: the specimen follows floor 1, its force used a sample later.
  ideal_dir = fullfile(dir, 'ideal');
  r = vrths_run('seismic', 'binary', binary, 'out', ideal_dir, 'record', 'file', 'seismic.file', record, ...
                'partition', 3, 'seismic.actuator', 'ideal');
  m = jsondecode(fileread(fullfile(ideal_dir, 'metrics.json')));
  check_criteria(r, ideal_dir, 'ideal');
  check(strcmp(r.metrics.seismic.actuator, 'ideal') && strcmp(r.metrics.seismic.partition, '3'), 'ideal case');
  check(isequal(r.x_m, r.x_n_1) && m.benchmark.J2 == 0, 'the ideal specimen follows floor 1');
  check(strcmp(r.units.f_e, 'N'), 'f_e in newtons');
  nrms = @(a, b) 100 * std(a - b, 1) / std(b, 1);
  peak = @(a, b) 100 * max(abs(a - b)) / max(abs(b));
  J = [nrms(r.x_m, r.x_ref_1), peak(r.x_m, r.x_ref_1), nrms(r.x_n_2, r.x_ref_2), nrms(r.x_n_3, r.x_ref_3), ...
       peak(r.x_n_2, r.x_ref_2), peak(r.x_n_3, r.x_ref_3)];
  for j = 4:9
    want = m.benchmark.(sprintf('J%d', j));
    check(want > 0 && abs(J(j - 3) - want) <= 1e-9 * want, sprintf('J%d from the MAT columns %.12g against %.12g', ...
                                                                   j, J(j - 3), want));
  end

  % A bad record: an error naming the key and the value, nothing written.
  try
    vrths_run('seismic', 'binary', binary, 'out', fullfile(dir, 'bad'), 'record', 'nosuch');
    check(false, 'a bad record is an error');
  catch err
    check(~isempty(strfind(err.message, 'seismic.record')) && ~isempty(strfind(err.message, 'nosuch')), ...
          ['the error names the key and the value: ' err.message]);
  end
  check(exist(fullfile(dir, 'bad'), 'dir') ~= 7, 'a bad record writes nothing');
  fprintf('octave seismic toolbox: all checks passed\n');
end

function check_criteria(r, dir, what)
  % results.mat's J1-J9 are metrics.json's, the same doubles: read from its
  % text by str2double (Octave's jsondecode may round the last bit).
  text = fileread(fullfile(dir, 'metrics.json'));
  for j = 1:9
    name = sprintf('J%d', j);
    value = regexp(text, ['"' name '": ([^,\n]+)'], 'tokens', 'once');
    check(~isempty(value), [what ': metrics.json has ' name]);
    check(r.metrics.benchmark.(name) == str2double(value{1}), ...
          sprintf('%s: %s %.17g in results.mat, %s in metrics.json', what, name, r.metrics.benchmark.(name), ...
                  value{1}));
  end
end

function check(ok, what)
  if ~ok
    error('test_seismic_toolbox: FAILED: %s', what);
  end
end
