function vrths_plot_example(file)
%VRTHS_PLOT_EXAMPLE  The Fig. 6 chirp with drc, run from MATLAB/Octave and plotted.
%
%   vrths_plot_example          plots on screen; without a display (no
%                               DISPLAY on Linux) to vrths_plot_example.png
%   vrths_plot_example(FILE)    writes the figure to FILE (PNG), display or not
%
%   Runs `vrths chirp --controller drc` (reference engine, 5 s), then plots
%   the reference and the table's displacement and the tracking error, and
%   prints J1-J3 beside J2 recomputed from the series (docs/MODEL.md
%   section 9: J2 = 100 std(x_m - x_d) / std(x_d)). Set the environment
%   variable VRTHS to the binary if vrths is not on the PATH.
%
%   Octave without a display draws with its gnuplot toolkit (Debian:
%   gnuplot-nox, and fonts-freefont-otf for Octave's text); without it the
%   run is still made and printed, and the error says what to install.

  r = vrths_run('chirp', 'controller', 'drc', 'engine', 'reference', 'chirp.duration', 5);
  e = r.x_table - r.x_ref;
  fprintf('drc: J1 %.2f ms, J2 %.2f %% (from the series: %.2f %%), J3 %.2f %%\n', ...
          r.metrics.J1_delay_ms, r.metrics.J2_nrms_percent, 100 * std(e) / std(r.x_ref), ...
          r.metrics.J3_peak_percent);

  headless = isunix() && ~ismac() && isempty(getenv('DISPLAY'));
  to_file = nargin >= 1 || headless;
  if nargin < 1
    file = 'vrths_plot_example.png';
  end
  device = '-dpng';
  if to_file && exist('OCTAVE_VERSION', 'builtin') ~= 0 && headless
    % Octave's qt and fltk toolkits need a display; gnuplot writes PNG
    % through its cairo terminal (its -dpng would need Ghostscript).
    has_gnuplot = any(strcmp(available_graphics_toolkits(), 'gnuplot'));
    if has_gnuplot
      [status, ~] = system(['"' gnuplot_binary() '" --version 2>/dev/null']);
      has_gnuplot = status == 0;
    end
    if ~has_gnuplot
      error(['vrths_plot_example: Octave has no graphics toolkit without a display (qt and fltk ' ...
             'need one); install gnuplot (Debian: apt-get install gnuplot-nox fonts-freefont-otf) to ' ...
             'write %s, or run with a display. The run itself is done (J2 %.2f %% above).'], ...
            file, r.metrics.J2_nrms_percent);
    end
    warning('off', 'Octave:gnuplot-graphics');  % that it is discouraged: it is what there is here
    warning('off', 'print:nogs');               % pngcairo needs no Ghostscript
    graphics_toolkit('gnuplot');
    device = '-dpngcairo';
  end

  if to_file
    f = figure('visible', 'off');
  else
    f = figure();
  end
  top = subplot(2, 1, 1);
  plot(r.t, 1e3 * r.x_ref, r.t, 1e3 * r.x_table);
  ylabel('displacement [mm]');
  legend('x_{ref}', 'x_{table}');
  title(sprintf('chirp, %s on the %s engine', r.metrics.controller, r.metrics.engine));
  bottom = subplot(2, 1, 2);
  plot(r.t, 1e3 * e);
  xlabel(['t [' r.units.t ']']);
  ylabel('x_{table} - x_{ref} [mm]');
  if strcmp(device, '-dpngcairo')
    % gnuplot draws the subplots' boxes to the figure's edges: the title
    % and the x label fell outside.
    set(findall(f, '-property', 'fontsize'), 'fontsize', 8);
    set(top, 'outerposition', [0 0.5 1 0.45]);
    set(bottom, 'outerposition', [0 0.05 1 0.45]);
  end
  if to_file
    print(f, file, device, '-S900,600');
    close(f);
    fprintf('-> %s\n', file);
  end
end
