tr_test(test_html tr_html)
