// An error on line 3 of this included file.
float f(float x) {
    return x * nothing_here;
}
