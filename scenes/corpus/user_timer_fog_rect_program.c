/* Written for fixedlight by a helper who had read only the README (the first "new user" trial of
 * programs, issue 12); kept as written. Its odd frames are fogged (not comparable; the others are
 * compared), and its lit floor shows the known defect rect-drawn-as-quad.
 *
 * e) a timer animates a GLU sphere on a GLU cylinder over a glRectf floor; fog is on in odd
   frames only, and a flat-shaded glRectf banner is drawn unlit. Exits after 6 ticks. */
#include <GL/glut.h>
#include <stdlib.h>

static int tick = 0;
static GLUquadric *quad;

static void display(void)
{
    GLfloat lpos[] = { 1.0f, 4.0f, 3.0f, 1.0f };
    GLfloat fogc[] = { 0.6f, 0.6f, 0.6f, 1.0f };
    GLfloat red[] = { 0.8f, 0.2f, 0.1f, 1.0f };
    GLfloat grey[] = { 0.6f, 0.6f, 0.6f, 1.0f };
    GLfloat floor_c[] = { 0.3f, 0.3f, 0.5f, 1.0f };

    glClearColor(0.6f, 0.6f, 0.6f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(40.0, 1.0, 1.0, 40.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    gluLookAt(0, 3, 10, 0, 1, 0, 0, 1, 0);
    glLightfv(GL_LIGHT0, GL_POSITION, lpos);

    if (tick % 2) {
        glEnable(GL_FOG);
        glFogi(GL_FOG_MODE, GL_LINEAR);
        glFogf(GL_FOG_START, 6.0f);
        glFogf(GL_FOG_END, 16.0f);
        glFogfv(GL_FOG_COLOR, fogc);
    } else {
        glDisable(GL_FOG);
    }

    glEnable(GL_LIGHTING);
    /* floor: a rect in the x-z plane */
    glMaterialfv(GL_FRONT, GL_AMBIENT_AND_DIFFUSE, floor_c);
    glPushMatrix();
    glRotatef(-90.0f, 1, 0, 0);
    glNormal3f(0, 0, 1);
    glRectf(-4.0f, -4.0f, 4.0f, 4.0f);
    glPopMatrix();

    /* pillar */
    glMaterialfv(GL_FRONT, GL_AMBIENT_AND_DIFFUSE, grey);
    glPushMatrix();
    glRotatef(-90.0f, 1, 0, 0);
    gluCylinder(quad, 0.4, 0.3, 1.5, 20, 4);
    glPopMatrix();

    /* ball bouncing */
    glMaterialfv(GL_FRONT, GL_AMBIENT_AND_DIFFUSE, red);
    glPushMatrix();
    glTranslatef(0.0f, 2.0f + 0.25f * (tick % 3), 0.0f);
    gluSphere(quad, 0.5, 24, 16);
    glPopMatrix();

    /* unlit banner, flat shaded */
    glDisable(GL_LIGHTING);
    glShadeModel(GL_FLAT);
    glColor3f(1.0f, 0.9f, 0.2f);
    glRectf(-3.0f, 4.0f, -1.0f, 4.5f);
    glShadeModel(GL_SMOOTH);

    glutSwapBuffers();
}

static void timer(int v)
{
    (void)v;
    tick++;
    if (tick > 6) exit(0);
    glutPostRedisplay();
    glutTimerFunc(100, timer, 0);
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH);
    glutInitWindowSize(256, 256);
    glutCreateWindow("fogtimer");
    quad = gluNewQuadric();
    gluQuadricNormals(quad, GLU_SMOOTH);
    glEnable(GL_LIGHT0);
    glEnable(GL_DEPTH_TEST);
    glutDisplayFunc(display);
    glutTimerFunc(100, timer, 0);
    glutMainLoop();
    return 0;
}
