; Faster IEEE single multiply and add for the on-board EKF (docs/decisions.md 55).
;
; The link wraps avr-libc's __mulsf3, __addsf3 and __subsf3 (-Wl,--wrap=...): every float multiply,
; add and subtract of the firmware comes here first. These handle the operands the filter has,
; normal numbers whose result is normal, in one flat routine each: no nested calls into avr-libc's
; __fp_split3 / __mulsf3x / __fp_round, one pass that rounds as it packs. Anything else (a zero
; product operand, a denormal, an infinity or a NaN, an exponent that could leave the normal range)
; jumps with the operands untouched to avr-libc's own routine (__real___mulsf3, ...), so the results
; are those of avr-libc bit for bit (IEEE round to nearest, ties to even) for every input: checked
; against it in simavr by tests/devices/fw_float_test (FwFastFloat.*). The one difference: an add
; whose exact result underflows the normal range (|a + b| < 2^-126 from cancellation) returns a zero
; of a's sign here, a denormal in avr-libc; the EKF's numbers are > 1e-25.
;
; AVR ABI (avr-gcc): a in r25:r24:r23:r22, b in r21:r20:r19:r18, result in r25:r24:r23:r22;
; r18-r27, r30, r31, r0 and T are free; r1 is zero on entry and must be on return.
; The jumps to avr-libc are rjmp, not jmp: binutils' --relax shortened a jmp here and moved the
; following global symbol 2 bytes too far (__wrap___mulsf3 then started at the ret before it).
; An rjmp needs no relaxing; a target beyond +-4 KB would be a link error, not a silent misplacement.

; ---------------------------------------------------------------------------------------------
; a * b
        .section .text.fw_mulsf3, "ax", @progbits
; (here: the branches reach it)
.Lmul_slow:
        rjmp    __real___mulsf3
.Lmul_a0:                       ; a zero times a finite b: a zero of the product's sign
        or      r30, r23        ; (r30: a's mantissa bits 6-0 and 1 zero; denormal -> avr-libc)
        or      r30, r22
        brne    .Lmul_slow
        rjmp    6f
.Lmul_b0:
        or      r31, r19
        or      r31, r18
        brne    .Lmul_slow
6:      eor     r25, r21
        andi    r25, 0x80
        clr     r24
        clr     r23
        clr     r22
        ret

        .global __wrap___mulsf3
        .type __wrap___mulsf3, @function
__wrap___mulsf3:
        mov     r27, r25        ; exponent of a -> r27
        mov     r30, r24
        lsl     r30
        rol     r27
        mov     r26, r21        ; exponent of b -> r26
        mov     r31, r20
        lsl     r31
        rol     r26
        cpi     r27, 0xFF       ; inf or NaN
        breq    .Lmul_slow
        cpi     r26, 0xFF
        breq    .Lmul_slow
        tst     r27
        breq    .Lmul_a0        ; zero or denormal
        tst     r26
        breq    .Lmul_b0
        ; e = ea + eb - 127 must be in [1, 252]: normalising (+1) and rounding (+1) then stay <= 254.
        add     r27, r26
        brcs    1f
        subi    r27, 127        ; sum < 256: e = sum - 127, needs sum >= 128
        breq    .Lmul_slow
        brcs    .Lmul_slow
        rjmp    2f
1:      cpi     r27, 124        ; sum >= 256: e = sum - 127 = r27 + 129, needs r27 <= 123
        brsh    .Lmul_slow
        subi    r27, 127        ; (r27 + 129 mod 256)
2:      mov     r26, r25
        eor     r26, r21
        bst     r26, 7          ; T = the product's sign
        mov     r25, r27        ; r25 = e
        ori     r24, 0x80       ; the hidden bits
        ori     r20, 0x80
        ; the 48-bit product of the mantissas: r18 r22 r26 r27 r31 r30 (P5 ... P0)
        mul     r22, r18        ; a0 b0
        movw    r30, r0
        mul     r23, r18        ; a1 b0
        eor     r27, r27
        add     r31, r0
        adc     r27, r1
        mul     r22, r19        ; a0 b1
        eor     r26, r26
        add     r31, r0
        adc     r27, r1
        adc     r26, r26
        mul     r22, r20        ; a0 b2
        eor     r22, r22
        add     r27, r0
        adc     r26, r1
        adc     r22, r22
        mul     r24, r18        ; a2 b0
        eor     r18, r18
        add     r27, r0
        adc     r26, r1
        adc     r22, r18
        mul     r23, r19        ; a1 b1
        add     r27, r0
        adc     r26, r1
        adc     r22, r18
        mul     r24, r19        ; a2 b1
        add     r26, r0
        adc     r22, r1
        adc     r18, r18
        mul     r23, r20        ; a1 b2
        eor     r19, r19
        add     r26, r0
        adc     r22, r1
        adc     r18, r19
        mul     r24, r20        ; a2 b2
        add     r22, r0
        adc     r18, r1
        clr     r1
        ; the product is in [2^46, 2^48): its top bit at P5 bit 7 (e + 1) or bit 6 (shift left once)
        sbrc    r18, 7
        rjmp    3f
        lsl     r30
        rol     r31
        rol     r27
        rol     r26
        rol     r22
        rol     r18
        rjmp    4f
3:      inc     r25
4:      ; mantissa r18 r22 r26; round bit r27 bit 7; sticky r27 bits 6-0, r31, r30
        lsl     r27
        brcc    .Lmul_pack
        or      r27, r31
        or      r27, r30
        brne    5f
        sbrs    r26, 0          ; a tie: to even
        rjmp    .Lmul_pack
5:      subi    r26, 0xFF       ; + 1
        sbci    r22, 0xFF
        sbci    r18, 0xFF
        brne    .Lmul_pack
        ldi     r18, 0x80       ; 2.0: mantissa 1.0, exponent + 1 (<= 254)
        inc     r25
.Lmul_pack:
        mov     r23, r22
        mov     r22, r26
        mov     r24, r18
        lsl     r24             ; drop the hidden bit
        lsr     r25             ; exponent's low bit into r24's top
        ror     r24
        bld     r25, 7
        ret
        .size __wrap___mulsf3, .-__wrap___mulsf3

; ---------------------------------------------------------------------------------------------
        .section .text.fw_addsf3, "ax", @progbits
; (here: the branches reach it)
.Ladd_slow:
        rjmp    __real___addsf3

; a - b = a + (-b), as avr-libc's __subsf3
        .global __wrap___subsf3
        .type __wrap___subsf3, @function
__wrap___subsf3:
        subi    r21, 0x80
        ; fall through
        .size __wrap___subsf3, .-__wrap___subsf3

; a + b
        .global __wrap___addsf3
        .type __wrap___addsf3, @function
__wrap___addsf3:
        mov     r27, r25        ; exponent of a -> r27
        mov     r30, r24
        lsl     r30
        rol     r27
        mov     r26, r21        ; exponent of b -> r26
        mov     r30, r20
        lsl     r30
        rol     r26
        ; |a| >= |b|: compare (exponent, mantissa), swap otherwise
        cp      r22, r18
        cpc     r23, r19
        mov     r30, r24
        andi    r30, 0x7F
        mov     r31, r20
        andi    r31, 0x7F
        cpc     r30, r31
        cpc     r27, r26
        brsh    1f
        movw    r30, r22
        movw    r22, r18
        movw    r18, r30
        movw    r30, r24
        movw    r24, r20
        movw    r20, r30
        mov     r30, r27
        mov     r27, r26
        mov     r26, r30
1:      ; the larger magnitude: normal, else avr-libc (inf, NaN, denormal); zero: both are
        cpi     r27, 0xFF
        breq    .Ladd_slow
        tst     r27
        brne    2f
        mov     r30, r24
        andi    r30, 0x7F
        or      r30, r23
        or      r30, r22
        brne    .Ladd_slow      ; a denormal
        and     r25, r21        ; 0 + 0: -0 only for -0 + -0
        ret
2:
        ; the smaller: zero -> a exactly; denormal -> avr-libc
        tst     r26
        brne    2f
        mov     r30, r20
        andi    r30, 0x7F
        or      r30, r19
        or      r30, r18
        brne    .Ladd_slow
        ret
2:      mov     r30, r27        ; d = ea - eb >= 0
        sub     r30, r26
        cpi     r30, 26         ; |b| < half an ulp of a's binade below: a + b rounds to a
        brlo    3f
        ret
3:      mov     r26, r30        ; r26 = d
        bst     r25, 7          ; T = the result's sign, a's
        eor     r21, r25        ; r21 bit 7: the signs differ, subtract
        ori     r24, 0x80       ; the hidden bits
        ori     r20, 0x80
        clr     r25             ; a's guard byte
        clr     r31             ; b's guard byte
        clr     r30             ; sticky: the bits shifted out below b's guard byte (non-zero: some)
        ; b >> d: bytes, then bits
        cpi     r26, 8
        brlo    5f
4:      or      r30, r31
        mov     r31, r18
        mov     r18, r19
        mov     r19, r20
        clr     r20
        subi    r26, 8
        cpi     r26, 8
        brsh    4b
        cpse    r30, r1         ; sticky to 0 / 1, so the bit loop's counts cannot wrap it
        ldi     r30, 1
5:      tst     r26
        breq    7f
6:      lsr     r20
        ror     r19
        ror     r18
        ror     r31
        adc     r30, r1
        dec     r26
        brne    6b
7:      sbrc    r21, 7
        rjmp    .Ladd_sub
        add     r25, r31
        adc     r22, r18
        adc     r23, r19
        adc     r24, r20
        brcc    .Ladd_round
        ror     r24             ; carry out: one bit right, exponent + 1
        ror     r23
        ror     r22
        ror     r25
        adc     r30, r1
        inc     r27
        cpi     r27, 0xFF
        breq    .Ladd_inf
        rjmp    .Ladd_round
.Ladd_sub:
        cp      r1, r30         ; C = sticky: the bits below b's guard byte borrow one
        sbc     r25, r31
        sbc     r22, r18
        sbc     r23, r19
        sbc     r24, r20        ; >= 0 since |a| >= |b|
        brmi    .Ladd_round     ; no cancellation (d >= 2 leaves at most one bit to shift)
        mov     r0, r24
        or      r0, r23
        or      r0, r22
        or      r0, r25
        breq    .Ladd_zero      ; a + (-a): +0
8:      tst     r24
        brne    9f
        mov     r24, r23        ; a byte left
        mov     r23, r22
        mov     r22, r25
        clr     r25
        subi    r27, 8
        brcs    .Ladd_under
        breq    .Ladd_under
        rjmp    8b
9:      sbrc    r24, 7
        rjmp    .Ladd_round
        lsl     r25             ; a bit left
        rol     r22
        rol     r23
        rol     r24
        dec     r27
        breq    .Ladd_under
        rjmp    9b
.Ladd_round:                    ; mantissa r24 r23 r22, round bit r25 bit 7, sticky r25 bits 6-0 and r30
        lsl     r25
        brcc    .Ladd_pack
        or      r25, r30
        brne    1f
        sbrs    r22, 0          ; a tie: to even
        rjmp    .Ladd_pack
1:      subi    r22, 0xFF       ; + 1
        sbci    r23, 0xFF
        sbci    r24, 0xFF
        brne    .Ladd_pack
        ldi     r24, 0x80
        inc     r27
.Ladd_pack:
        cpi     r27, 0xFF
        breq    .Ladd_inf
        mov     r25, r27
        lsl     r24             ; drop the hidden bit
        lsr     r25
        ror     r24
        bld     r25, 7
        ret
.Ladd_inf:                      ; overflow: infinity of the result's sign, as avr-libc
        ldi     r25, 0x7F
        ldi     r24, 0x80
        clr     r23
        clr     r22
        bld     r25, 7
        ret
.Ladd_under:                    ; below the normal range: a zero of the result's sign (see the top)
        clr     r25
        bld     r25, 7
        clr     r24
        clr     r23
        clr     r22
        ret
.Ladd_zero:
        clr     r25
        clr     r24
        clr     r23
        clr     r22
        ret
        .size __wrap___addsf3, .-__wrap___addsf3

