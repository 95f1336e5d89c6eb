function r = vrths_run(command, varargin)
%VRTHS_RUN  Run a vrths command and return its results as a struct.
%
%   r = vrths_run('chirp', 'controller', 'drc', 'engine', 'reference', ...
%                 'chirp.duration', 5);
%   plot(r.t, r.x_ref, r.t, r.x_table); r.metrics.J2_nrms_percent
%
%   s = vrths_run('seismic', 'record', 'el-centro', 'partition', 1);
%   s.metrics.benchmark.J2, plot(s.t, s.x_ref_1, s.t, s.x_n_1)
%
%   COMMAND is a vrths command that writes a run directory or a sweep's:
%   chirp, vbi, excite, seismic, sweep. Each name-value pair becomes an
%   option of the command line: a dotted key ('table.kp', 0.3 ->
%   --table.kp 0.3) or any option of the command ('study', 'my.ini' ->
%   --study my.ini; seismic's 'record', 'partition').
%   Values: numbers (exactly, %.17g; a vector becomes a comma list),
%   text, and true/false, which are on/off for a key and, for the options
%   that take no value (compare-standard, isolate, render), the option
%   given or left out.
%
%   Two names are vrths_run's own:
%     'out'     the run directory (default: a new temporary directory)
%     'binary'  the vrths program (default: the environment variable VRTHS,
%               else vrths on the PATH)
%
%   vrths_run adds --output.mat on, runs the program and returns
%   vrths_load(out): the time series as column vectors named as in
%   timeseries.csv, and the structs metrics, config and units (a sweep: the
%   columns of results.csv; seismic: its J1-J9 in metrics.benchmark, the
%   floors x_n_1.. and x_ref_1.. among the columns). Exit status 3 (an
%   interlock stopped the run, its data kept) returns the results with a
%   warning; any other failure is an error quoting what vrths printed.
%
%   See also VRTHS_LOAD, VRTHS_PLOT_EXAMPLE.

  if nargin < 1 || ~ischar(command)
    error('vrths_run: the first argument is the command, e.g. ''chirp''');
  end
  if mod(numel(varargin), 2) ~= 0
    error('vrths_run: options come in name-value pairs');
  end
  binary = getenv('VRTHS');
  if isempty(binary)
    binary = 'vrths';
  end
  out = '';
  flags = {'compare-standard', 'isolate', 'render'};
  args = {};
  for i = 1:2:numel(varargin)
    name = varargin{i};
    value = varargin{i + 1};
    if ~ischar(name)
      error('vrths_run: option %d: a name must be text', (i + 1) / 2);
    end
    switch name
      case 'binary'
        binary = value;
        continue;
      case 'out'
        out = value;
        continue;
    end
    if any(strcmp(name, flags))
      if isequal(value, true)
        args{end + 1} = ['--' name];  %#ok<AGROW>
      end
      continue;
    end
    args = [args, {['--' name], option_text(value)}];  %#ok<AGROW>
  end
  if isempty(out)
    out = tempname();
  end
  args = [{command}, args, {'--output.mat', 'on', '--out', out}];
  line = quote(binary);
  for i = 1:numel(args)
    line = [line ' ' quote(args{i})];  %#ok<AGROW>
  end
  [status, text] = system([line ' 2>&1']);
  if status == 3
    warning('vrths_run:stopped', 'vrths %s stopped early (exit 3): %s', command, strtrim(text));
  elseif status ~= 0
    error('vrths_run:failed', 'vrths %s failed (exit %d): %s', command, status, strtrim(text));
  end
  r = vrths_load(out);
end

function t = option_text(value)
  if islogical(value) && isscalar(value)
    if value
      t = 'on';
    else
      t = 'off';
    end
  elseif isnumeric(value)
    parts = arrayfun(@(x) sprintf('%.17g', x), double(value(:)'), 'UniformOutput', false);
    t = strjoin(parts, ',');
  elseif ischar(value)
    t = value;
  else
    error('vrths_run: a value must be a number, text or true/false');
  end
end

function q = quote(s)
  % One word for the shell: in single quotes, a quote inside as '\''.
  q = ['''' strrep(s, '''', '''\''''') ''''];
end
