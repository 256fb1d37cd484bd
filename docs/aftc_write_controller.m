% aftc_write_controller(K, path): writes the state-space controller K (an Octave `ss` object,
% package control) as an aftc controller file for aftc-design --controller-file.
%
%   K: inputs  y = [zs' m/s, phi' rad/s, defl_f m, defl_r m] (4),
%      outputs u = [uf, ur] N (2), positive feedback u = K y (docs/own_gains.md).
%      Continuous (K.Ts == 0) or discrete with its sample time (K.Ts > 0: rate_hz = 1 / K.Ts).
%   Numbers are written with 17 significant digits: aftc reads back the same doubles.
function aftc_write_controller(K, path)
  [A, B, C, D] = ssdata(K);
  Ts = get(K, 'tsam');
  if size(B, 2) ~= 4 || size(C, 1) ~= 2
    error('aftc_write_controller: K must have 4 inputs and 2 outputs (it has %d and %d)', size(B, 2), size(C, 1));
  end
  if Ts < 0
    error('aftc_write_controller: a discrete K needs its sample time (K.Ts = %g)', Ts);
  end
  f = fopen(path, 'w');
  if f < 0
    error('aftc_write_controller: cannot write %s', path);
  end
  fprintf(f, '# aftc controller written by aftc_write_controller.m (docs/own_gains.md)\n');
  if Ts == 0
    fprintf(f, 'time: continuous\n');
  else
    fprintf(f, 'time: discrete\nrate_hz: %.17g\n', 1 / Ts);
  end
  write_matrix(f, 'Ac', A);
  write_matrix(f, 'Bc', B);
  write_matrix(f, 'Cc', C);
  write_matrix(f, 'Dc', D);
  fclose(f);
end

function write_matrix(f, name, M)
  if isempty(M)
    fprintf(f, '%s: []\n', name);
    return;
  end
  fprintf(f, '%s:\n', name);
  for i = 1:size(M, 1)
    fprintf(f, '  - [%s]\n', strjoin(arrayfun(@(v) sprintf('%.17g', v), M(i, :), 'UniformOutput', false), ', '));
  end
end
