function check_mat_recording(mat_file, report_file, csv_dir, dds_run)
% CHECK_MAT_RECORDING  Checks a run's MAT file in Octave against its report.json and CSVs.
%   check_mat_recording(MAT_FILE, REPORT_FILE, CSV_DIR, DDS_RUN)
% Every case of REPORT_FILE is a struct of MAT_FILE (aftc_run.cases names them) holding every
% column of CSV_DIR/<case>.csv, each value equal to the CSV's: the same double, or the double the
% CSV's text was printed from (the CSV has 9 significant digits, t 6 decimals). Every column has
% its unit; flags are logical, stamp_ns int64; the case's report is report.json's entry, every
% figure equal (to the last place, as jsondecode reads it). DDS_RUN: a run over DDS (stamp_ns not compared, since it is the wall clock of
% the run, but present and positive; the case's transport figures in its report).
% Stops with an error naming the case, column and row at the first difference.
  r = load(mat_file);
  report = jsondecode(fileread(report_file));
  cases = report.cases;
  if isstruct(cases)
    cases = num2cell(cases);
  end
  assert(isfield(r, 'aftc_run'), '%s: no aftc_run', mat_file);
  vars = r.aftc_run.cases;
  assert(iscell(vars) && numel(vars) == numel(cases), '%s: %d case variables, report.json %d cases', ...
         mat_file, numel(vars), numel(cases));
  run = rmfield(report, 'cases');
  compare_json('aftc_run', run, rmfield(r.aftc_run, {'cases', 'case_names'}));
  exact = 0;
  printed = 0;
  for i = 1:numel(cases)
    want = cases{i};
    v = vars{i};
    assert(isfield(r, v), '%s: no variable %s', mat_file, v);
    if isfield(want, 'mat_variable')
      assert(strcmp(want.mat_variable, v), 'report.json names %s, the MAT file %s', want.mat_variable, v);
    end
    s = r.(v);
    assert(strcmp(s.name, want.name), '%s.name is %s, report.json %s', v, s.name, want.name);
    assert(strcmp(r.aftc_run.case_names{i}, want.name), 'aftc_run.case_names{%d} is %s', i, r.aftc_run.case_names{i});
    compare_json([v '.report'], want, s.report);
    [e, p] = compare_columns(v, s, fullfile(csv_dir, [want.name '.csv']), dds_run);
    exact = exact + e;
    printed = printed + p;
    if dds_run
      assert(isfield(s.report, 'transport'), '%s.report has no transport figures', v);
      assert(s.report.transport.samples == numel(s.t), '%s.report.transport.samples is not the sample count', v);
      assert(all(s.stamp_ns > 0), '%s.stamp_ns: a sample without its wall stamp', v);
    end
  end
  printf('%s: %d case(s), %d columns each: %d values equal the CSV (%d the same double, %d as the CSV prints it)\n', ...
         mat_file, numel(cases), numel(r.(vars{1}).columns), exact + printed, exact, printed);
end

function [exact, printed] = compare_columns(v, s, csv_file, dds_run)
  fid = fopen(csv_file);
  assert(fid >= 0, 'cannot open %s', csv_file);
  header = strsplit(fgetl(fid), ',');
  fclose(fid);
  data = dlmread(csv_file, ',', 1, 0);
  assert(isequal(header(:), s.columns(:)), '%s.columns differ from the header of %s', v, csv_file);
  assert(size(data, 2) == numel(header), '%s: %d values per line, %d columns', csv_file, size(data, 2), numel(header));
  assert(strcmp(class(s.detected), 'logical') && strcmp(class(s.stamp_ns), 'int64'), ...
         '%s: flags must be logical, stamp_ns int64', v);
  exact = 0;
  printed = 0;
  for j = 1:numel(header)
    name = header{j};
    assert(isfield(s, name), '%s has no column %s', v, name);
    assert(isfield(s.units, name) && ischar(s.units.(name)) && ~isempty(s.units.(name)), '%s.units.%s missing', v, name);
    m = s.(name);
    assert(any(strcmp(class(m), {'double', 'logical', 'int64'})), '%s.%s is of class %s', v, name, class(m));
    assert(isequal(size(m), [size(data, 1), 1]), '%s.%s has %d rows, %s %d', v, name, numel(m), csv_file, size(data, 1));
    if dds_run && strcmp(name, 'stamp_ns')
      continue;
    end
    c = data(:, j);
    if ~strcmp(class(m), 'double')
      bad = find(double(m) ~= c, 1);
      assert(isempty(bad), '%s.%s(%d) = %d, CSV %d', v, name, bad, double(m(bad)), c(bad));
      exact = exact + numel(m);
      continue;
    end
    same = m == c;
    fmt = '%.9g\n';
    if strcmp(name, 't')
      fmt = '%.6f\n';
    end
    rounded = sscanf(sprintf(fmt, m(~same)), '%f');
    ok = same;
    ok(~same) = rounded == c(~same);
    bad = find(~ok, 1);
    assert(isempty(bad), '%s.%s(%d) = %.17g, CSV %.17g', v, name, bad, m(bad), c(bad));
    exact = exact + sum(same);
    printed = printed + sum(~same);
  end
end

function compare_json(where, want, got)
% report.json's value WANT (as jsondecode gives it) against the MAT file's GOT, exactly.
  if isstruct(want) && numel(want) == 1 && isstruct(got)
    for f = fieldnames(want)'
      assert(isfield(got, f{1}), '%s.%s missing', where, f{1});
      compare_json([where '.' f{1}], want.(f{1}), got.(f{1}));
    end
  elseif (isstruct(want) || iscell(want)) && iscell(got)
    if isstruct(want)
      want = num2cell(want);
    end
    assert(numel(want) == numel(got), '%s: %d elements, report.json %d', where, numel(got), numel(want));
    for k = 1:numel(want)
      compare_json(sprintf('%s{%d}', where, k), want{k}, got{k});
    end
  elseif ischar(want)
    assert(ischar(got) && (strcmp(want, got) || (isempty(want) && isempty(got))), '%s is ''%s'', report.json ''%s''', where, num2str(got), want);
  elseif islogical(want)
    assert(islogical(got) && isequal(want, got), '%s is not report.json''s %d', where, want);
  elseif isnumeric(want) && isempty(want)
    assert((isnumeric(got) && all(isnan(got(:)))) || (iscell(got) && isempty(got)), ...
           '%s: report.json has null or [], the MAT file neither NaN nor an empty cell', where);
  elseif isnumeric(want)
    % Within one unit in the last place: Octave's jsondecode does not always round to the
    % nearest double (0.0012420664688821415 reads as ...417); the unit test reads the MAT
    % file's figures back exactly.
    assert(isnumeric(got) && isequal(size(got(:)), size(want(:))) && ...
           all(abs(double(got(:)) - want(:)) <= eps(abs(want(:))) | double(got(:)) == want(:)), ...
           '%s = %.17g, report.json %.17g', where, double(got(1)), want(1));
  else
    error('%s: report.json value of class %s not compared', where, class(want));
  end
end
