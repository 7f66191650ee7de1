xof 0303txt 0032
// regression: the whitespace/comment skip backtracked exponentially before a bad byte
Frame a {                                                                                                                                                                                                        @ }
