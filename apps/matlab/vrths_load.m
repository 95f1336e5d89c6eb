function r = vrths_load(path)
%VRTHS_LOAD  Read the results of a vrths run or sweep.
%
%   r = vrths_load('runs/chirp')          % a run directory (its results.mat)
%   r = vrths_load('runs/chirp/results.mat')
%
%   A run (r.kind = 'run'): each column of timeseries.csv as a column vector
%   of the same name (r.t, r.x_ref, r.x_table, ...), r.columns (the column
%   names in file order), r.units (column -> unit text), r.metrics
%   (metrics.json as a struct), r.config (every key, '.' written '_':
%   r.config.table_kp), and for vbi --compare-standard r.standard (the
%   standard model's columns). A seismic run: its criteria in
%   r.metrics.benchmark (J1 .. J9), its case in r.metrics.seismic, the
%   floors as r.x_n_1 .. and r.x_ref_1 ... A sweep (r.kind = 'sweep'):
%   each column of results.csv as a column vector, one row per case (text
%   columns as cells).
%   The MAT-file is written by runs with output.mat = on (vrths_run sets
%   it); docs/OUTPUTS.md describes it and the name mapping.
%
%   See also VRTHS_RUN.

  if nargin < 1 || ~ischar(path)
    error('vrths_load: give a run directory or a MAT-file');
  end
  file = path;
  if exist(path, 'dir') == 7
    file = fullfile(path, 'results.mat');
    if exist(file, 'file') ~= 2
      error('vrths_load:missing', ...
            'vrths_load: %s has no results.mat (run with --output.mat on, or vrths_run)', path);
    end
  elseif exist(path, 'file') ~= 2
    error('vrths_load:missing', 'vrths_load: no such file or directory: %s', path);
  end
  r = load(file);
  if ~isfield(r, 'kind')
    error('vrths_load:format', 'vrths_load: %s is not a vrths results.mat', file);
  end
end
