#!/usr/bin/env python3
"""Adds up the JUnit XML files of one `make test` run (gtest, rosunit inside
rostest, pytest) and prints one line per file and the closing
`N passed, N failed, N skipped` line. Exit status 1 if anything failed.

rostest writes two files per launch file: rosunit-TESTNAME.xml with the test
node's own cases (TESTNAME: the <test test-name=...>), and rostest-*.xml with one
wrapper case named "test" + TESTNAME. The wrapper only adds information when the
test node died before writing its own results, so it counts (as one failure)
only then. A launch file run twice with different arguments (CMakeLists.txt's
ARGS) must give its test a different test-name per run, or the second run's
rosunit file replaces the first's.
"""
import glob
import os
import sys
import xml.etree.ElementTree as ElementTree


def count_cases(path, skip_reasons=None, failure_reasons=None):
    """Returns (passed, failed, skipped) for one JUnit file; appends skip reasons to `skip_reasons` and
    failed cases (name: message) to `failure_reasons`."""
    try:
        root = ElementTree.parse(path).getroot()
    except ElementTree.ParseError:
        if failure_reasons is not None:
            failure_reasons.append('(the file is not valid JUnit XML)')
        return 0, 1, 0
    passed = failed = skipped = 0
    for case in root.iter('testcase'):
        skip = case.find('skipped')
        failure = case.find('failure')
        if failure is None:
            failure = case.find('error')
        if failure is not None:
            failed += 1
            if failure_reasons is not None:
                message = (failure.get('message') or failure.text or '').strip().splitlines()
                failure_reasons.append('%s: %s' % (case.get('name'), message[-1][:300] if message else ''))
        elif skip is not None or case.get('result') == 'skipped' or case.get('status') == 'notrun':
            skipped += 1
            if skip_reasons is not None:
                reason = skip.get('message', '') if skip is not None else ''
                skip_reasons.append('%s: %s' % (case.get('name'), reason))
        else:
            passed += 1
    return passed, failed, skipped


def wrapped_test_names(path):
    """The test-names of a rostest wrapper's cases ("test" + test-name)."""
    try:
        root = ElementTree.parse(path).getroot()
    except ElementTree.ParseError:
        return []
    return [case.get('name')[len('test'):] for case in root.iter('testcase')
            if (case.get('name') or '').startswith('test')]


def summarize(results_dir, extra_failures=()):
    files = sorted(glob.glob(os.path.join(results_dir, '**', '*.xml'), recursive=True))
    inner = {os.path.basename(f)[len('rosunit-'):] for f in files if os.path.basename(f).startswith('rosunit-')}
    totals = [0, 0, 0]
    lines = []
    for path in files:
        name = os.path.basename(path)
        reasons, failures = [], []
        passed, failed, skipped = count_cases(path, reasons, failures)
        if name.startswith('rostest-'):
            wrapped = [test_name + '.xml' for test_name in wrapped_test_names(path)]
            if failed == 0 or any(count_cases(os.path.join(os.path.dirname(path), 'rosunit-' + inner_name))[1] > 0
                                  for inner_name in wrapped if inner_name in inner):
                continue
            passed, failed, skipped = 0, 1, 0
        lines.append('%-60s %3d passed, %d failed, %d skipped' % (name, passed, failed, skipped))
        lines.extend('    skipped %s' % reason for reason in reasons)
        lines.extend('    FAILED %s %s' % (name, failure) for failure in failures)
        totals = [totals[0] + passed, totals[1] + failed, totals[2] + skipped]
    for failure in extra_failures:
        lines.append('%-60s   0 passed, 1 failed, 0 skipped' % failure)
        lines.append('    FAILED %s' % failure)
        totals[1] += 1
    return lines, totals


def main(argv):
    if len(argv) < 2:
        sys.stderr.write('usage: summarize_test_results.py RESULTS_DIR [FAILED_CHECK ...]\n')
        return 2
    lines, (passed, failed, skipped) = summarize(argv[1], argv[2:])
    for line in lines:
        print(line)
    if passed + failed + skipped == 0:
        print('no test results found in %s' % argv[1])
        failed = 1
    print('%d passed, %d failed, %d skipped' % (passed, failed, skipped))
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
