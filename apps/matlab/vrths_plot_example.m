%VRTHS_PLOT_EXAMPLE  The Fig. 6 chirp with drc, run from MATLAB/Octave and plotted.
%
%   Runs `vrths chirp --controller drc` (reference engine, 5 s), then plots
%   the reference and the table's displacement and the tracking error, and
%   prints J1-J3 beside J2 recomputed from the series (docs/MODEL.md
%   section 9: J2 = 100 std(x_m - x_d) / std(x_d)). Set the environment
%   variable VRTHS to the binary if vrths is not on the PATH.

r = vrths_run('chirp', 'controller', 'drc', 'engine', 'reference', 'chirp.duration', 5);
e = r.x_table - r.x_ref;
fprintf('drc: J1 %.2f ms, J2 %.2f %% (from the series: %.2f %%), J3 %.2f %%\n', ...
        r.metrics.J1_delay_ms, r.metrics.J2_nrms_percent, 100 * std(e) / std(r.x_ref), ...
        r.metrics.J3_peak_percent);

figure;
subplot(2, 1, 1);
plot(r.t, 1e3 * r.x_ref, r.t, 1e3 * r.x_table);
ylabel('displacement [mm]');
legend('x_{ref}', 'x_{table}');
title(sprintf('chirp, %s on the %s engine', r.metrics.controller, r.metrics.engine));
subplot(2, 1, 2);
plot(r.t, 1e3 * e);
xlabel(['t [' r.units.t ']']);
ylabel('x_{table} - x_{ref} [mm]');
